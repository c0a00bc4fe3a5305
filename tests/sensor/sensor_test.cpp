#include "sensor/sensor.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <set>

#include "sensor/noise.hpp"

using namespace aeoss;

namespace {
Camera seed_camera() {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.tan_half_h = std::tan(2.0 * 3.141592653589793 / 180.0);
  c.tan_half_v = std::tan(1.5 * 3.141592653589793 / 180.0);
  return c;
}
TransferFunction gaussian(double across, double down) {
  TransferFunction t;
  t.kind = KernelKind::gaussian;
  t.gaussian_width_arcmin = across;
  t.gaussian_height_arcmin = down;
  return t;
}
}  // namespace

TEST_CASE("the seed's 5x5 weights sum to 100 and are symmetric", "[sensor][seed]") {
  const auto& w = seed_5x5_weights();
  REQUIRE(w.size() == 25);
  CHECK(std::accumulate(w.begin(), w.end(), 0.0) == 100.0);
  CHECK(w[12] == 8.0);  // the centre
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) CHECK(w[y * 5 + x] == w[(4 - y) * 5 + (4 - x)]);
}

TEST_CASE("the seed's Gaussian: 0.375' per element, 2.5' x 1.85' covers 7 x 5 elements",
          "[sensor][seed]") {
  const ElementSize e = element_size(seed_camera());
  CHECK(e.horizontal_arcmin == Approx(0.375).epsilon(1e-12));  // 4° × 60 / 640
  CHECK(e.vertical_arcmin == Approx(0.375).epsilon(1e-12));    // 3° × 60 / 480
  CHECK(gaussian_support(2.5, e.horizontal_arcmin) == 7);
  CHECK(gaussian_support(1.85, e.vertical_arcmin) == 5);
  CHECK(gaussian_support(3.0, 0.375) == 9);  // exactly 8 elements: the next odd count
  const Kernel k = make_kernel(gaussian(2.5, 1.85), e);
  REQUIRE(k.width == 7);
  REQUIRE(k.height == 5);
  CHECK(k.separable());
  CHECK(std::accumulate(k.weights.begin(), k.weights.end(), 0.0) == Approx(1.0).epsilon(1e-6));
  // σ = size / 4: along the line the outermost element (3 × 0.375′ off) has
  // exp(−½ (1.125 / 0.625)²) of the centre's weight.
  CHECK(k.weights[2 * 7 + 6] / k.weights[2 * 7 + 3] ==
        Approx(std::exp(-0.5 * 1.8 * 1.8)).epsilon(1e-5));
  CHECK(k.weights[0 * 7 + 3] / k.weights[2 * 7 + 3] ==
        Approx(std::exp(-0.5 * std::pow(2 * 0.375 / (1.85 / 4), 2))).epsilon(1e-5));
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i)
      CHECK(k.weights[static_cast<std::size_t>(j * 7 + i)] ==
            k.weights[static_cast<std::size_t>((4 - j) * 7 + (6 - i))]);
}

TEST_CASE("normalized kernels preserve a flat field, edges included", "[sensor]") {
  const ToneImage flat(37, 23, 123.5f);
  TransferFunction uniform;
  uniform.kind = KernelKind::uniform;
  uniform.width = 5;
  uniform.height = 3;
  TransferFunction weights{KernelKind::weights, 5, 5, seed_5x5_weights(), 0, 0};
  for (const TransferFunction& t : {weights, uniform, gaussian(2.5, 1.85)}) {
    const ToneImage out = convolve(flat, make_kernel(t, {0.375, 0.375}));
    for (float v : out.pixels) CHECK(v == Approx(123.5f).epsilon(1e-6));
  }
}

TEST_CASE("the transfer function spreads a point by its weights", "[sensor]") {
  ToneImage point(11, 11, 0.0f);
  point.at(5, 5) = 100.0f;
  const ToneImage out = convolve(point, kernel_from_weights(5, 5, seed_5x5_weights()));
  const auto& w = seed_5x5_weights();
  for (int j = -2; j <= 2; ++j)
    for (int i = -2; i <= 2; ++i)
      CHECK(out.at(5 + i, 5 + j) == Approx(w[(2 - j) * 5 + (2 - i)]).epsilon(1e-5));
  CHECK(out.at(0, 0) == 0.0f);
}

TEST_CASE("the separable fast path matches the full sum", "[sensor]") {
  CHECK_FALSE(kernel_from_weights(5, 5, seed_5x5_weights()).separable());
  // An outer product given as explicit weights is found separable.
  const std::vector<double> col{1, 2, 1}, row{1, 4, 6, 4, 1};
  std::vector<double> w;
  for (double c : col)
    for (double r : row) w.push_back(c * r);
  const Kernel k = kernel_from_weights(5, 3, w);
  REQUIRE(k.separable());
  ToneImage image(64, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 64; ++x) image.at(x, y) = static_cast<float>((x * 37 + y * 91) % 256);
  for (const Kernel& kk : {k, make_kernel(gaussian(2.5, 1.85), {0.375, 0.375})}) {
    const ToneImage fast = convolve(image, kk), full = convolve_direct(image, kk);
    for (std::size_t i = 0; i < fast.size(); ++i)
      CHECK(fast.pixels[i] == Approx(full.pixels[i]).margin(1e-3));
  }
}

TEST_CASE("the sensitivity pattern on a flat field: lines, and columns", "[sensor]") {
  ToneImage image(4, 20, 200.0f);
  apply_sensitivity_pattern(image, seed_sensitivity_pattern());
  const double expected[] = {0.70, 0.75, 1.00, 0.85, 0.70, 0.95, 1.00, 0.95};
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 4; ++x) CHECK(image.at(x, y) == Approx(200.0 * expected[y % 8]));
  ToneImage both(6, 4, 100.0f);
  apply_sensitivity_pattern(both, {1.0, 0.5}, {1.0, 0.9, 0.8});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      CHECK(both.at(x, y) == Approx(100.0 * (y % 2 ? 0.5 : 1.0) * (1.0 - 0.1 * (x % 3))));
}

TEST_CASE("quantization keeps 2^bits levels, clips to black and white, and inverts for black-hot",
          "[sensor]") {
  ToneImage ramp(256, 1);
  for (int x = 0; x < 256; ++x) ramp.at(x, 0) = static_cast<float>(x) + 0.5f;
  ToneImage fine(65536, 1);
  for (int x = 0; x < 65536; ++x) fine.at(x, 0) = static_cast<float>(x) * 255.0f / 65535.0f;
  for (int bits : {1, 3, 8, 12}) {
    const DisplayImage d = quantize(fine, 1.0, 0.0, bits);
    std::set<std::uint16_t> levels(d.levels.pixels.begin(), d.levels.pixels.end());
    CHECK(levels.size() == (1u << bits));
    CHECK(*levels.begin() == 0);
    CHECK(*levels.rbegin() == (1u << bits) - 1);
    CHECK(d.display8(0) == 0);
    CHECK(d.display8(65535) == 255);
    CHECK(d.display16(65535) == 65535);
  }
  CHECK(quantize(ramp, 1.0, 0.0, 3).levels.at(100, 0) == 3);  // floor(100.5 / 255 · 8)
  CHECK(quantize(ramp, 1.0, 0.0, 1).levels.at(127, 0) == 1);  // 127.5: the upper half
  CHECK(quantize(ramp, 1.0, 0.0, 1).levels.at(126, 0) == 0);
  // Gain 2: the upper half of the range becomes full white (the seed's example).
  const DisplayImage g = quantize(ramp, 2.0, 0.0, 8);
  CHECK(g.levels.at(64, 0) == 129);
  for (int x = 128; x < 256; ++x) CHECK(g.levels.at(x, 0) == 255);
  CHECK(quantize(ramp, 1.0, -100.0, 8).levels.at(50, 0) == 0);
  const DisplayImage b = quantize(ramp, 1.0, 0.0, 8, Polarity::black_hot);
  const DisplayImage w = quantize(ramp, 1.0, 0.0, 8);
  for (int x = 0; x < 256; ++x)
    CHECK(b.levels.at(x, 0) == 255 - w.levels.at(x, 0));  // the white-hot levels mirrored
}

TEST_CASE("the normal quantile is exact to many digits", "[sensor][noise]") {
  CHECK(normal_quantile(0.5) == Approx(0.0).margin(1e-15));
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-13));
  CHECK(normal_quantile(0.001) == Approx(-3.090232306167814).epsilon(1e-13));
  CHECK(normal_quantile(1e-9) == Approx(-5.997807015007686).epsilon(1e-11));
}

namespace {
/// Chi-square of `values` against `bins` equiprobable bins whose upper edges are `edge(k)`.
template <class Edge>
double chi_square(const std::vector<double>& values, int bins, Edge edge) {
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  for (double v : values) {
    int k = 0;
    while (k < bins - 1 && v > edge(k)) ++k;
    ++counts[static_cast<std::size_t>(k)];
  }
  const double expected = static_cast<double>(values.size()) / bins;
  double chi = 0.0;
  for (double c : counts) chi += (c - expected) * (c - expected) / expected;
  return chi;
}
}  // namespace

TEST_CASE("noise has its distribution: mean, deviation and a chi-square on the histogram",
          "[sensor][noise]") {
  constexpr int bins = 20;
  constexpr double critical = 43.82;  // chi-square, 19 degrees of freedom, p = 0.001
  for (NoiseShape shape : {NoiseShape::gaussian, NoiseShape::uniform}) {
    ToneImage a(200, 200, 128.0f), b = a, c = a;
    add_noise(a, 10.0, NoiseModel::additive, shape, 5, 3);
    add_noise(b, 10.0, NoiseModel::additive, shape, 5, 3);
    add_noise(c, 10.0, NoiseModel::additive, shape, 5, 4);
    CHECK(a == b);
    CHECK_FALSE(a == c);
    std::vector<double> z;
    double sum = 0, sum2 = 0;
    for (float v : a.pixels) {
      z.push_back((v - 128.0) / 25.5);  // 10 % of 255
      sum += z.back(), sum2 += z.back() * z.back();
    }
    const double n = static_cast<double>(z.size());
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    CHECK(std::abs(mean) < 4.0 / std::sqrt(n));  // four standard errors
    CHECK(std::abs(sd - 1.0) < 4.0 / std::sqrt(2 * n));
    const double chi =
        shape == NoiseShape::gaussian
            ? chi_square(z, bins, [](int k) { return normal_quantile((k + 1.0) / bins); })
            : chi_square(z, bins,
                         [](int k) { return std::sqrt(3.0) * (2.0 * (k + 1.0) / bins - 1.0); });
    CHECK(chi < critical);
    if (shape == NoiseShape::uniform)
      for (double v : z) CHECK(std::abs(v) <= std::sqrt(3.0) + 1e-5);
  }
}

TEST_CASE("signal-dependent noise grows as the square root of the signal", "[sensor][noise]") {
  auto deviation = [](float level) {
    ToneImage image(200, 200, level);
    add_noise(image, 10.0, NoiseModel::signal_dependent, NoiseShape::gaussian, 9, 1);
    double s = 0, s2 = 0;
    for (float v : image.pixels) s += v - level, s2 += (v - level) * (v - level);
    const double n = static_cast<double>(image.size());
    return std::sqrt(s2 / n - (s / n) * (s / n));
  };
  CHECK(deviation(255.0f) == Approx(25.5).epsilon(0.02));
  CHECK(deviation(63.75f) ==
        Approx(12.75).epsilon(0.02));  // a quarter of the signal: half the deviation
  CHECK(deviation(0.0f) == 0.0);
}

TEST_CASE("Frame 4 is its steps in the seed's order", "[sensor]") {
  ToneImage tones(50, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x) tones.at(x, y) = static_cast<float>((x * 13 + y * 7) % 200 + 20);
  SensorSettings s;
  REQUIRE(sensor_preset("flir", s));
  s.gain = 1.5;
  s.brightness = -20.0;
  s.bits = 6;
  s.polarity = Polarity::black_hot;
  s.column_gains = {1.0, 0.9};
  const SensorFrame f{{0.375, 0.375}, 11, 4, std::nullopt};
  ToneImage signal = convolve(tones, make_kernel(s.transfer, f.element));
  apply_sensitivity_pattern(signal, s.line_gains, s.column_gains);
  add_noise(signal, s.noise_percent, s.noise_model, s.noise_shape, 11, 4);
  CHECK(run_frame4(tones, s, f).levels ==
        quantize(signal, 1.5, -20.0, 6, Polarity::black_hot).levels);
}

TEST_CASE("presets and bad settings", "[sensor][errors]") {
  SensorSettings s;
  REQUIRE(sensor_preset("flir", s));
  CHECK(s.noise_percent == 25.0);
  CHECK(s.noise_model == NoiseModel::additive);
  CHECK(s.line_gains == seed_sensitivity_pattern());
  CHECK(s.transfer.weights == seed_5x5_weights());
  CHECK(validate(s).empty());
  SensorSettings l, l4;
  REQUIRE(sensor_preset("llltv", l));
  REQUIRE(sensor_preset("lllltv", l4));
  CHECK(l == l4);
  CHECK(l.preset == "llltv");
  CHECK(l.noise_model == NoiseModel::signal_dependent);
  CHECK(l.line_gains == std::vector<double>{1.0});
  REQUIRE(sensor_preset("visual", s));
  CHECK(s.transfer.weights == std::vector<double>{1.0});
  CHECK(s.noise_percent == 0.0);
  CHECK_FALSE(sensor_preset("radar", s));
  s.transfer.width = 4;
  CHECK(validate(s) == "kernel width must be odd, from 1 to 99");
  REQUIRE(sensor_preset("visual", s));
  s.transfer.weights = {0.0};
  CHECK(validate(s) == "the weights must have a positive sum (they are normalized by it)");
  REQUIRE(sensor_preset("visual", s));
  s.bits = 17;
  CHECK(validate(s) == "bits must be between 1 and 16");
  s.bits = 0;
  CHECK(validate(s) == "bits must be between 1 and 16");
  s.bits = 8;
  s.noise_percent = -1;
  CHECK(validate(s) == "noise must be at least 0 %");
  s.noise_percent = 0;
  s.transfer = gaussian(60.0, 1.0);
  CHECK(validate(s).empty());
  CHECK(validate(s, {0.375, 0.375}) ==
        "the Gaussian covers more than 99 elements at this field of view and resolution");
}

TEST_CASE("noise values do not depend on the instruction set or the line split",
          "[sensor][noise]") {
  // 16 at a time with AVX-512, then 8 with AVX2, where the machine has them (10 015 =
  // 625 · 16 + 8 + 7), against one at a time on the portable path.
  for (NoiseShape shape : {NoiseShape::gaussian, NoiseShape::uniform}) {
    std::vector<float> line(10015);
    unit_noise(3, 7, 5, static_cast<int>(line.size()), shape, line.data());
    int tails = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      float one = 0.0f;
      unit_noise(3, 7, 5 + i, 1, shape, &one);
      CHECK(one == line[i]);
      if (std::abs(one) > 3.35f) ++tails;
    }
    if (shape == NoiseShape::gaussian)
      CHECK(tails > 0);  // octaves far out in the tails were exercised
  }
}

TEST_CASE("the full sum does not depend on where a line is split into blocks", "[sensor]") {
  // Columns 0–31 of the wide image go through 32-wide blocks; in the narrow image the
  // same columns (shifted by 1) fall in the tail path.
  ToneImage wide(64, 9), narrow(31, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 64; ++x) wide.at(x, y) = static_cast<float>((x * 29 + y * 53) % 251);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 31; ++x) narrow.at(x, y) = wide.at(x + 10, y);
  const Kernel k = kernel_from_weights(5, 5, seed_5x5_weights());
  const ToneImage a = convolve_direct(wide, k), b = convolve_direct(narrow, k);
  for (int y = 0; y < 9; ++y)
    for (int x = 2; x < 29; ++x) CHECK(b.at(x, y) == a.at(x + 10, y));
}

TEST_CASE("Gaussian noise is the normal quantile of its element's 32 bits", "[sensor][noise]") {
  // Against the exact quantile (Acklam refined by Halley, ~1e-15) at the extremes, at
  // the median, and at 200 000 bit patterns spread over all 32 octaves of either tail.
  auto exact = [](std::uint32_t bits) {
    return normal_quantile((static_cast<double>(bits) + 0.5) * 0x1.0p-32);
  };
  double worst = 0.0;
  auto check = [&](std::uint32_t bits) {
    const double error = std::abs(gaussian_noise_value(bits) - exact(bits));
    worst = std::max(worst, error);
  };
  for (std::uint32_t bits : {0u, 1u, 2u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFEu, 0xFFFFFFFFu})
    check(bits);
  std::uint32_t x = 12345;
  for (int n = 0; n < 200000; ++n) {
    x = x * 1664525u + 1013904223u;
    check(x >> (n % 32));     // small values: far into the lower tail
    check(~(x >> (n % 32)));  // and the upper
  }
  CHECK(worst < 2.5e-4);
  CHECK(gaussian_noise_value(0) == Approx(-6.3).margin(0.05));
  CHECK(gaussian_noise_value(0xFFFFFFFFu) == -gaussian_noise_value(0));
  CHECK(gaussian_noise_value(0x80000000u) == -gaussian_noise_value(0x7FFFFFFFu));
}

TEST_CASE("uniform noise is its element's 32 bits, scaled", "[sensor][noise]") {
  std::vector<float> line(40);
  unit_noise(8, 2, 1000, 40, NoiseShape::uniform, line.data());
  for (std::uint64_t i = 0; i < 40; ++i) {
    const std::uint32_t bits = noise_bits(8, 2, 1000 + i);
    const float u = (static_cast<float>(bits >> 8) + 0.5f) * 0x1.0p-24f;
    CHECK(line[i] == (2.0f * u - 1.0f) * 1.7320508f);
  }
  CHECK(noise_bits(8, 2, 5) != noise_bits(8, 3, 5));
  CHECK(noise_bits(8, 2, 5) != noise_bits(9, 2, 5));
}
