#include "sensor/sensor.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <set>

using namespace aeoss;

TEST_CASE("the seed's 5x5 weights sum to 100 and are symmetric", "[sensor][seed]") {
  const auto& w = seed_5x5_weights();
  REQUIRE(w.size() == 25);
  CHECK(std::accumulate(w.begin(), w.end(), 0.0) == 100.0);
  CHECK(w[12] == 8.0);  // the centre
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) CHECK(w[y * 5 + x] == w[(4 - y) * 5 + (4 - x)]);
}

TEST_CASE("a normalized kernel preserves a flat field, edges included", "[sensor]") {
  const ToneImage flat(37, 23, 123.5f);
  const ToneImage out = apply_transfer_function(flat, 5, 5, seed_5x5_weights());
  for (float v : out.pixels) CHECK(v == Approx(123.5f).epsilon(1e-6));
}

TEST_CASE("the transfer function spreads a point by its weights", "[sensor]") {
  ToneImage point(11, 11, 0.0f);
  point.at(5, 5) = 100.0f;
  const ToneImage out = apply_transfer_function(point, 5, 5, seed_5x5_weights());
  const auto& w = seed_5x5_weights();
  for (int j = -2; j <= 2; ++j)
    for (int i = -2; i <= 2; ++i)
      CHECK(out.at(5 + i, 5 + j) == Approx(w[(2 - j) * 5 + (2 - i)]).epsilon(1e-5));
  CHECK(out.at(0, 0) == 0.0f);
}

TEST_CASE("the sensitivity pattern repeats down the lines", "[sensor]") {
  ToneImage image(4, 20, 200.0f);
  apply_sensitivity_pattern(image, seed_sensitivity_pattern());
  const double expected[] = {0.70, 0.75, 1.00, 0.85, 0.70, 0.95, 1.00, 0.95};
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 4; ++x) CHECK(image.at(x, y) == Approx(200.0 * expected[y % 8]));
}

TEST_CASE("quantization keeps 2^bits levels and clips to black and white", "[sensor]") {
  ToneImage ramp(256, 1);
  for (int x = 0; x < 256; ++x) ramp.at(x, 0) = static_cast<float>(x) + 0.5f;
  for (int bits : {1, 3, 8}) {
    const DisplayImage d = quantize(ramp, 1.0, 0.0, bits);
    std::set<std::uint16_t> levels(d.levels.pixels.begin(), d.levels.pixels.end());
    CHECK(levels.size() == (1u << bits));
    CHECK(*levels.rbegin() == (1u << bits) - 1);
    CHECK(d.display8(0) == 0);
    CHECK(d.display8(255) == 255);
  }
  // Gain 2: the upper half of the range becomes full white (the seed's example).
  const DisplayImage g = quantize(ramp, 2.0, 0.0, 8);
  CHECK(g.levels.at(64, 0) == 129);
  for (int x = 128; x < 256; ++x) CHECK(g.levels.at(x, 0) == 255);
  CHECK(quantize(ramp, 1.0, -100.0, 8).levels.at(50, 0) == 0);
}

TEST_CASE("noise is deterministic per (seed, frame, pixel) and has its deviation", "[sensor]") {
  ToneImage a(200, 200, 128.0f), b = a, c = a;
  add_noise(a, 10.0, 5, 3);
  add_noise(b, 10.0, 5, 3);
  add_noise(c, 10.0, 5, 4);
  CHECK(a == b);
  CHECK(!(a == c));
  double sum = 0, sum2 = 0;
  for (float v : a.pixels) sum += v - 128.0, sum2 += (v - 128.0) * (v - 128.0);
  const double n = static_cast<double>(a.size());
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  CHECK(sd == Approx(25.5).epsilon(0.02));  // 10 % of 255
}

TEST_CASE("presets and bad settings", "[sensor][errors]") {
  SensorSettings s;
  REQUIRE(sensor_preset("flir", s));
  CHECK(s.noise_percent == 25.0);
  CHECK(s.line_gains.size() == 8);
  CHECK(validate(s).empty());
  CHECK_FALSE(sensor_preset("radar", s));
  s.kernel_width = 4;
  CHECK(validate(s) == "the transfer-function kernel must have odd width and height");
  REQUIRE(sensor_preset("visual", s));
  s.kernel = {0.0};
  CHECK(validate(s) == "the kernel's weights must have a positive sum");
  REQUIRE(sensor_preset("visual", s));
  s.bits = 17;
  CHECK(validate(s) == "bits must be between 1 and 16");
  s.bits = 8;
  s.noise_percent = -1;
  CHECK(validate(s) == "noise must be at least 0 %");
}
