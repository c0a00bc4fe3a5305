#include "sensor/sensor.hpp"

#include <algorithm>
#include <cmath>

#include "sensor/noise.hpp"

namespace aeoss {

std::uint8_t DisplayImage::display8(std::size_t i) const {
  const unsigned top = (1u << bits) - 1u;
  return static_cast<std::uint8_t>((levels.pixels[i] * 255u + top / 2) / top);
}

std::uint16_t DisplayImage::display16(std::size_t i) const {
  const unsigned top = (1u << bits) - 1u;
  return static_cast<std::uint16_t>((levels.pixels[i] * 65535u + top / 2) / top);
}

ElementSize element_size(const Camera& c) {
  constexpr double arcmin_per_radian = 180.0 * 60.0 / 3.141592653589793;
  return {2.0 * std::atan(c.tan_half_h) * arcmin_per_radian / c.width,
          2.0 * std::atan(c.tan_half_v) * arcmin_per_radian / c.height};
}

SensorFrame sensor_frame(const FrameSpec& spec) {
  return {element_size(spec.camera), spec.seed, spec.frame, std::nullopt};
}

namespace {
bool gains_ok(const std::vector<double>& gains) {
  if (gains.empty()) return false;
  return std::all_of(gains.begin(), gains.end(),
                     [](double g) { return g >= 0.0 && std::isfinite(g); });
}
}  // namespace

std::string validate(const SensorSettings& s, ElementSize element) {
  if (std::string problem = validate(s.transfer, element); !problem.empty()) return problem;
  if (!gains_ok(s.line_gains)) return "sensitivity gains must be at least 0 (and at least one)";
  if (!gains_ok(s.column_gains))
    return "column sensitivity gains must be at least 0 (and at least one)";
  if (!(s.noise_percent >= 0.0) || !std::isfinite(s.noise_percent))
    return "noise must be at least 0 %";
  if (!std::isfinite(s.gain) || !std::isfinite(s.brightness))
    return "gain and brightness must be finite";
  if (s.auto_gain.window < 1) return "the automatic-gain window must be at least 1 frame";
  if (!(s.auto_gain.low_percent >= 0.0 && s.auto_gain.low_percent < s.auto_gain.high_percent &&
        s.auto_gain.high_percent <= 100.0))
    return "automatic-gain percentiles must satisfy 0 <= low < high <= 100";
  if (s.bits < 1 || s.bits > 16) return "bits must be between 1 and 16";
  return {};
}

void apply_sensitivity_pattern(ToneImage& image, const std::vector<double>& line_gains,
                               const std::vector<double>& column_gains) {
  const bool columns = !(column_gains.size() == 1 && column_gains[0] == 1.0);
  std::vector<float> across(static_cast<std::size_t>(image.width), 1.0f);
  if (columns)
    for (std::size_t x = 0; x < across.size(); ++x)
      across[x] = static_cast<float>(column_gains[x % column_gains.size()]);
  for (int y = 0; y < image.height; ++y) {
    const auto g = static_cast<float>(line_gains[static_cast<std::size_t>(y) % line_gains.size()]);
    float* row = image.row(y);
    if (columns)
      for (int x = 0; x < image.width; ++x) row[x] *= g * across[static_cast<std::size_t>(x)];
    else if (g != 1.0f)
      for (int x = 0; x < image.width; ++x) row[x] *= g;
  }
}

DisplayImage quantize(const ToneImage& image, double gain, double brightness, int bits,
                      Polarity polarity) {
  DisplayImage out{Image<std::uint16_t>(image.width, image.height), bits};
  // In float: the levels are at most 16 bits, far inside float's 24-bit precision.
  const auto g = static_cast<float>(gain), b = static_cast<float>(brightness);
  const auto scale = static_cast<float>(std::ldexp(1.0, bits) / 255.0);
  const std::int32_t top = (1 << bits) - 1;
  const bool black_hot = polarity == Polarity::black_hot;
  const float* in = image.pixels.data();
  std::uint16_t* levels = out.levels.pixels.data();
  for (std::size_t i = 0; i < image.size(); ++i) {
    const float v = std::min(std::max(g * in[i] + b, 0.0f), 255.0f);
    const std::int32_t level =
        std::min(static_cast<std::int32_t>(v * scale), top);  // v ≥ 0: truncation is floor
    levels[i] = static_cast<std::uint16_t>(black_hot ? top - level : level);
  }
  return out;
}

namespace {

/// Steps 2–6 on one scan line, fused: the same operations, in the same order, as
/// `apply_sensitivity_pattern`, `add_noise` and `quantize` one after the other. One
/// branch-free loop per combination of options, so that each vectorizes.
template <bool Noise, bool SignalDependent, bool BlackHot>
[[gnu::always_inline]] inline void display_loop(const float* signal, const float* gains,
                                                const float* z, int count, float sigma, float g,
                                                float b, float scale, std::int32_t top,
                                                std::uint16_t* out) {
  for (int x = 0; x < count; ++x) {
    float v = signal[x] * gains[x];
    if constexpr (Noise) {
      if constexpr (SignalDependent)
        v += sigma * std::sqrt(std::max(v, 0.0f) / 255.0f) * z[x];
      else
        v += sigma * z[x];
    }
    v = std::min(std::max(g * v + b, 0.0f), 255.0f);
    std::int32_t level =
        std::min(static_cast<std::int32_t>(v * scale), top);  // v ≥ 0: truncation is floor
    if constexpr (BlackHot) level = top - level;
    out[x] = static_cast<std::uint16_t>(level);
  }
}

[[gnu::always_inline]] inline void display_modes(const float* signal, const float* gains,
                                                 const float* z, int count, float sigma,
                                                 bool signal_dependent, float g, float b,
                                                 float scale, std::int32_t top, bool black_hot,
                                                 std::uint16_t* out) {
  const int mode = (z ? 4 : 0) + (signal_dependent ? 2 : 0) + (black_hot ? 1 : 0);
  switch (mode) {
    case 0:
    case 2:
      return display_loop<false, false, false>(signal, gains, z, count, sigma, g, b, scale, top,
                                               out);
    case 1:
    case 3:
      return display_loop<false, false, true>(signal, gains, z, count, sigma, g, b, scale, top,
                                              out);
    case 4:
      return display_loop<true, false, false>(signal, gains, z, count, sigma, g, b, scale, top,
                                              out);
    case 5:
      return display_loop<true, false, true>(signal, gains, z, count, sigma, g, b, scale, top, out);
    case 6:
      return display_loop<true, true, false>(signal, gains, z, count, sigma, g, b, scale, top, out);
    default:
      return display_loop<true, true, true>(signal, gains, z, count, sigma, g, b, scale, top, out);
  }
}

__attribute__((target_clones("avx2", "default"))) void display_line(
    const float* signal, const float* gains, const float* z, int count, float sigma,
    bool signal_dependent, float g, float b, float scale, std::int32_t top, bool black_hot,
    std::uint16_t* out) {
  display_modes(signal, gains, z, count, sigma, signal_dependent, g, b, scale, top, black_hot, out);
}

/// The same for AVX-512, in 512-bit vectors (GCC otherwise keeps to 256 bits; clang, which
/// builds the fuzz targets, has no such target option).
#if defined(__clang__)
#define AEOSS_DISPLAY_AVX512 "avx512f,avx512bw"
#else
#define AEOSS_DISPLAY_AVX512 "avx512f,avx512bw,prefer-vector-width=512"
#endif
__attribute__((target(AEOSS_DISPLAY_AVX512))) void display_line_avx512(
    const float* signal, const float* gains, const float* z, int count, float sigma,
    bool signal_dependent, float g, float b, float scale, std::int32_t top, bool black_hot,
    std::uint16_t* out) {
  display_modes(signal, gains, z, count, sigma, signal_dependent, g, b, scale, top, black_hot, out);
}

}  // namespace

DisplayImage run_frame4(const ToneImage& tones, const SensorSettings& s, const SensorFrame& f) {
  double gain = s.gain, brightness = s.brightness;
  if (s.auto_gain.enabled) {
    ToneRange range;
    if (f.auto_range) {
      range = *f.auto_range;
    } else {
      const ToneHistogram h = tone_histogram(tones);
      range = window_range({&h}, s.auto_gain.low_percent, s.auto_gain.high_percent);
    }
    double g = 1.0, b = 0.0;
    gain_for_range(range, g, b);
    // The user's gain and brightness act on the automatically mapped signal.
    gain = s.gain * g;
    brightness = s.gain * b + s.brightness;
  }
  const Kernel kernel = make_kernel(s.transfer, f.element);
  LineConvolver convolver(tones, kernel);
  DisplayImage out{Image<std::uint16_t>(tones.width, tones.height), s.bits};
  const bool columns = !(s.column_gains.size() == 1 && s.column_gains[0] == 1.0);
  const auto w = static_cast<std::size_t>(tones.width);
  std::vector<float> across(w, 1.0f), gains(w), signal(w), z(s.noise_percent > 0.0 ? w : 0);
  if (columns)
    for (std::size_t x = 0; x < w; ++x)
      across[x] = static_cast<float>(s.column_gains[x % s.column_gains.size()]);
  const auto sigma = static_cast<float>(s.noise_percent / 100.0 * 255.0);
  const auto scale = static_cast<float>(std::ldexp(1.0, s.bits) / 255.0);
  const std::int32_t top = (1 << s.bits) - 1;
  for (int y = 0; y < tones.height; ++y) {
    const auto g =
        static_cast<float>(s.line_gains[static_cast<std::size_t>(y) % s.line_gains.size()]);
    for (std::size_t x = 0; x < w; ++x) gains[x] = columns ? g * across[x] : g;
    convolver.line(y, signal.data());
    if (!z.empty())
      unit_noise(f.seed, f.frame, tones.index(0, y), tones.width, s.noise_shape, z.data());
    static const bool avx512 =
        __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
    (avx512 ? display_line_avx512 : display_line)(
        signal.data(), gains.data(), z.empty() ? nullptr : z.data(), tones.width, sigma,
        s.noise_model == NoiseModel::signal_dependent, static_cast<float>(gain),
        static_cast<float>(brightness), scale, top, s.polarity == Polarity::black_hot,
        out.levels.row(y));
  }
  return out;
}

const std::vector<double>& seed_5x5_weights() {
  static const std::vector<double> w = {
      3, 3, 3, 3, 3,  //
      3, 4, 7, 4, 3,  //
      3, 7, 8, 7, 3,  //
      3, 4, 7, 4, 3,  //
      3, 3, 3, 3, 3,  //
  };
  return w;
}

const std::vector<double>& seed_sensitivity_pattern() {
  static const std::vector<double> p = {0.70, 0.75, 1.00, 0.85, 0.70, 0.95, 1.00, 0.95};
  return p;
}

bool sensor_preset(std::string_view name, SensorSettings& out) {
  SensorSettings s;
  if (name == "visual") {
    // defaults: 1×1 kernel, no pattern, no noise, unit gain
  } else if (name == "flir") {
    s.transfer = {KernelKind::weights, 5, 5, seed_5x5_weights(), 0.0, 0.0};
    s.line_gains = seed_sensitivity_pattern();
    s.noise_percent = 25.0;
  } else if (name == "llltv" || name == "lllltv") {
    s.transfer = {KernelKind::weights, 5, 5, seed_5x5_weights(), 0.0, 0.0};
    s.noise_percent = 10.0;
    s.noise_model = NoiseModel::signal_dependent;
    name = "llltv";
  } else {
    return false;
  }
  s.preset = std::string(name);
  out = s;
  return true;
}

std::vector<std::string_view> sensor_preset_names() { return {"visual", "flir", "llltv"}; }

std::string_view to_string(KernelKind k) { return name_of(k); }
std::string_view to_string(NoiseModel m) { return name_of(m); }
std::string_view to_string(NoiseShape s) { return name_of(s); }
std::string_view to_string(Polarity p) { return name_of(p); }

std::string known_preset_names() {
  std::string names;
  for (auto n : sensor_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
  return names;
}

}  // namespace aeoss
