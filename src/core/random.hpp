#pragma once
/// Counter-based random numbers: a value is a pure function of (seed, stream, counter),
/// so noise for (seed, frame, pixel) is the same whatever order or thread draws it.
/// The mixer is SplitMix64's finalizer applied to a combination of the three keys;
/// uniform doubles take the top 53 bits.
#include <cmath>
#include <cstdint>

namespace aeoss {

inline constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// 64 random bits for (seed, stream, counter); `draw` selects one of several
/// independent values at the same counter.
inline constexpr std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream,
                                           std::uint64_t counter, std::uint64_t draw = 0) {
  return mix64(mix64(mix64(mix64(seed) ^ stream) ^ counter) ^ draw);
}

/// Uniform on [0, 1).
inline constexpr double random_uniform(std::uint64_t seed, std::uint64_t stream,
                                       std::uint64_t counter, std::uint64_t draw = 0) {
  return static_cast<double>(random_bits(seed, stream, counter, draw) >> 11) * 0x1.0p-53;
}

/// Standard normal (Box–Muller on two independent uniforms).
inline double random_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const double u1 = 1.0 - random_uniform(seed, stream, counter, 0);  // (0, 1]: log is finite
  const double u2 = random_uniform(seed, stream, counter, 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace aeoss
