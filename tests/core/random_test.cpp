#include "core/random.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace aeoss;

TEST_CASE("the mixer is SplitMix64's finalizer", "[random]") {
  // SplitMix64 seeded with 0 outputs these first (its reference implementation, Vigna):
  // the k-th output is the finalizer of k·0x9E3779B97F4A7C15, i.e. mix64((k − 1)·golden).
  constexpr std::uint64_t golden = 0x9E3779B97F4A7C15ull;
  CHECK(mix64(0) == 0xE220A8397B1DCDAFull);
  CHECK(mix64(golden) == 0x6E789E6AA1B965F4ull);
  CHECK(mix64(2 * golden) == 0x06C45D188009454Full);
}

TEST_CASE("counter-based draws depend only on their keys", "[random]") {
  // The same keys drawn in opposite orders, with other draws in between, give the same
  // values: no state is kept between calls.
  std::vector<std::uint64_t> forward, backward(64);
  for (std::uint64_t c = 0; c < 64; ++c) forward.push_back(random_bits(1, 2, c));
  for (std::uint64_t c = 64; c-- > 0;) {
    (void)random_normal(9, 9, c);
    backward[c] = random_bits(1, 2, c);
  }
  CHECK(forward == backward);
  CHECK(random_bits(1, 2, 3) != random_bits(1, 2, 4));
  CHECK(random_bits(1, 2, 3) != random_bits(1, 3, 3));
  CHECK(random_bits(1, 2, 3) != random_bits(2, 2, 3));
}

TEST_CASE("normal draws have mean 0 and deviation 1", "[random]") {
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = random_normal(7, 1, static_cast<std::uint64_t>(i));
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  CHECK(std::abs(mean) < 5.0 / std::sqrt(n));  // 5 standard errors
  CHECK(std::abs(var - 1.0) < 5.0 * std::sqrt(2.0 / n));
}
