#pragma once
/// Elapsed wall-clock time, for the timings the manifest and the reports record.
#include <chrono>

namespace aeoss {

using steady_clock = std::chrono::steady_clock;

/// Milliseconds from `start` to now.
inline double ms_since(steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(steady_clock::now() - start).count();
}

/// Seconds from `start` to now.
inline double seconds_since(steady_clock::time_point start) {
  return std::chrono::duration<double>(steady_clock::now() - start).count();
}

}  // namespace aeoss
