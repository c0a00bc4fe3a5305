#include "core/random.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace aeoss;

TEST_CASE("counter-based draws depend only on their keys", "[random]") {
  CHECK(random_bits(1, 2, 3) == random_bits(1, 2, 3));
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
  CHECK(std::abs(mean) < 5.0 / std::sqrt(n));    // 5 standard errors
  CHECK(std::abs(var - 1.0) < 5.0 * std::sqrt(2.0 / n));
}
