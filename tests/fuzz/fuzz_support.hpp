#pragma once
/// Shared by the libFuzzer targets in tests/fuzz/ (and by fuzz_replay.cpp, which runs the
/// same entry points over the corpora and the regression inputs in the normal builds).
///
/// Every reader takes a path, so a target writes its input to a file in a scratch folder
/// of its own (under /dev/shm when it exists, else TMPDIR or /tmp), beside any fixed
/// companion files it needs, and calls the reader exactly as `aeoss` does.
///
/// The oracle: the reader returns, or throws `InputError` whose message is one line that
/// names a file of the scratch folder (the README's promise: one located line). Any other
/// exception escapes and is a finding, as are sanitizer reports, timeouts and allocations
/// over libFuzzer's -malloc_limit_mb.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace aeoss::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path base = "/dev/shm";
    std::error_code ec;
    if (!std::filesystem::is_directory(base, ec)) {
      const char* tmp = std::getenv("TMPDIR");
      base = tmp ? tmp : "/tmp";
    }
    std::filesystem::path f = base / ("aeoss-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(scratch(), e);
    });
    return f;
  }();
  return folder;
}

/// Copies the fixed companion files of tests/fuzz/data/ into the scratch folder, once.
inline void copy_companions() {
  static const bool done = [] {
    for (const auto& entry : std::filesystem::directory_iterator(AEOSS_FUZZ_DATA))
      std::filesystem::copy_file(entry.path(), scratch() / entry.path().filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)done;
}

inline std::filesystem::path write_file(const std::string& name, std::string_view bytes) {
  const std::filesystem::path file = scratch() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
  return file;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `read`; an `InputError` is the expected outcome for bad input and must be one
/// line naming a file of the scratch folder.

template <class Read>
int expect_input_error_or_success(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string_view message = e.what();
    const bool one_line = message.find('\n') == std::string_view::npos && !message.empty();
    const bool located = message.substr(0, scratch().native().size()) == scratch().native();
    if (!one_line || !located) {
      std::fprintf(stderr, "fuzz: InputError is not one located line: \"%s\"\n", e.what());
      std::abort();
    }
  }
  return 0;
}

}  // namespace aeoss::fuzz
