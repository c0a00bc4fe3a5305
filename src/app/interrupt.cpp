#include "app/interrupt.hpp"

#include <fmt/format.h>
#include <signal.h>

#include <atomic>

namespace aeoss {

namespace {

std::atomic<int> received_signal{0};
struct sigaction previous_int, previous_term;

extern "C" void record_signal(int signal) { received_signal.store(signal); }

}  // namespace

InterruptWatch::InterruptWatch() {
  received_signal.store(0);
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: a second signal takes the default action and ends the process.
  // SA_RESTART: a write the signal interrupts carries on.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  // A signal the process was started ignoring (SIGINT for a shell's background job)
  // stays ignored, as the shell meant.
  sigaction(SIGINT, nullptr, &previous_int);
  sigaction(SIGTERM, nullptr, &previous_term);
  if (previous_int.sa_handler != SIG_IGN) sigaction(SIGINT, &action, nullptr);
  if (previous_term.sa_handler != SIG_IGN) sigaction(SIGTERM, &action, nullptr);
}

InterruptWatch::~InterruptWatch() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

int InterruptWatch::received() { return received_signal.load(); }

Interrupted::Interrupted(int signal, std::size_t done, std::size_t total)
    : std::runtime_error(fmt::format("interrupted after {} of {} frames", done, total)),
      signal_(signal) {}

}  // namespace aeoss
