#include "sensor/noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/random.hpp"

namespace aeoss {

namespace {

constexpr int intervals = 4096;
constexpr int exact_intervals = 8;  // on each side, where the quantile bends too fast to interpolate

struct QuantileTable {
  std::array<float, intervals + 1> knots{};  // Φ⁻¹(k / 4096); the two ends are never used
  QuantileTable() {
    for (int k = 1; k < intervals; ++k) knots[static_cast<std::size_t>(k)] =
        static_cast<float>(normal_quantile(static_cast<double>(k) / intervals));
  }
};

const QuantileTable& table() {
  static const QuantileTable t;
  return t;
}

float gaussian(std::uint32_t bits, const QuantileTable& t) {
  const std::uint32_t k = bits >> 20;  // which of the 4096 intervals
  if (k < exact_intervals || k >= intervals - exact_intervals)
    return static_cast<float>(normal_quantile((static_cast<double>(bits) + 0.5) * 0x1.0p-32));
  const float f = static_cast<float>(bits & 0xFFFFFu) * 0x1.0p-20f;
  const float a = t.knots[k], b = t.knots[k + 1];
  return a + f * (b - a);
}

}  // namespace

double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double low = 0.02425;
  double x = 0.0;
  if (p < low || p > 1.0 - low) {
    const double q = std::sqrt(-2.0 * std::log(p < low ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - low) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step against the exact distribution.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * 3.141592653589793) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

float unit_noise(std::uint32_t bits, NoiseShape shape) {
  if (shape == NoiseShape::uniform)
    return (static_cast<float>(bits) * 0x1.0p-32f * 2.0f - 1.0f) * 1.7320508f;  // ±√3: unit variance
  return gaussian(bits, table());
}

std::uint64_t noise_bits(std::uint64_t seed, int frame, std::uint64_t pair) {
  const std::uint64_t key = random_bits(seed, static_cast<std::uint64_t>(frame), 0x6E6F697365ull /* "noise" */);
  return mix64(key + pair * 0x9E3779B97F4A7C15ull);  // SplitMix64's sequence from the frame's key
}

void add_noise(ToneImage& image, double noise_percent, NoiseModel model, NoiseShape shape,
               std::uint64_t seed, int frame) {
  if (noise_percent <= 0.0) return;
  const auto sigma = static_cast<float>(noise_percent / 100.0 * 255.0);
  const QuantileTable& t = table();
  const std::uint64_t key = random_bits(seed, static_cast<std::uint64_t>(frame), 0x6E6F697365ull);
  float* px = image.pixels.data();
  const std::size_t n = image.size();
  for (std::size_t i = 0; i < n; i += 2) {
    const std::uint64_t bits = mix64(key + (i / 2) * 0x9E3779B97F4A7C15ull);
    const std::size_t count = std::min<std::size_t>(2, n - i);
    for (std::size_t h = 0; h < count; ++h) {
      const auto u = static_cast<std::uint32_t>(h == 0 ? bits : bits >> 32);
      const float z = shape == NoiseShape::uniform ? unit_noise(u, shape) : gaussian(u, t);
      float& v = px[i + h];
      const float s = model == NoiseModel::additive ? sigma : sigma * std::sqrt(std::max(v, 0.0f) / 255.0f);
      v += s * z;
    }
  }
}

}  // namespace aeoss
