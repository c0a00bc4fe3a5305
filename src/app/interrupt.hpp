#pragma once
/// SIGINT and SIGTERM during a batch run (every verb that loops over frames through
/// `FrameBatch`, app/batch.hpp: `render`, `sensor`, `crosscheck`, `truth`, `acquire`).
///
/// While an `InterruptWatch` lives, either signal only records itself (the handler
/// does nothing else) and restores the default action, so a second signal ends the
/// process at once. The batch loop stops starting frames, lets the frames in flight
/// finish (each is written atomically, so no temporary file stays behind), writes the
/// manifest of the frames that are complete (`render`, `sensor`; `truth` its legend,
/// COCO file and table; `crosscheck` and `acquire`, whose reports cover the whole
/// selection, write none), and throws `Interrupted`; the command
/// line prints "interrupted after N of M frames" and exits with 128 + the signal
/// (130 for SIGINT, 143 for SIGTERM), as a shell reports a process the signal ended.
/// A signal ignored when the run starts (SIGINT in a script's background job) stays ignored.
#include <cstddef>
#include <stdexcept>

namespace aeoss {

class InterruptWatch {
 public:
  InterruptWatch();
  ~InterruptWatch();
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;
  /// The signal received since construction, or 0.
  [[nodiscard]] static int received();
};

class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, std::size_t done, std::size_t total);
  [[nodiscard]] int exit_code() const { return 128 + signal_; }

 private:
  int signal_;
};

}  // namespace aeoss
