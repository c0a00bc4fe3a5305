#include "sensor/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/random.hpp"

namespace aeoss {

std::uint8_t DisplayImage::display8(std::size_t i) const {
  const unsigned top = (1u << bits) - 1u;
  return static_cast<std::uint8_t>((levels.pixels[i] * 255u + top / 2) / top);
}

std::string validate(const SensorSettings& s) {
  if (s.kernel_width < 1 || s.kernel_height < 1 || s.kernel_width % 2 == 0 ||
      s.kernel_height % 2 == 0)
    return "the transfer-function kernel must have odd width and height";
  if (s.kernel.size() != static_cast<std::size_t>(s.kernel_width * s.kernel_height))
    return "the kernel has " + std::to_string(s.kernel.size()) + " weights, expected " +
           std::to_string(s.kernel_width * s.kernel_height);
  if (!(std::accumulate(s.kernel.begin(), s.kernel.end(), 0.0) > 0.0))
    return "the kernel's weights must have a positive sum";
  if (s.line_gains.empty()) return "the sensitivity pattern needs at least one gain";
  for (double g : s.line_gains)
    if (!(g >= 0.0) || !std::isfinite(g)) return "sensitivity gains must be at least 0";
  if (!(s.noise_percent >= 0.0) || !std::isfinite(s.noise_percent))
    return "noise must be at least 0 %";
  if (!std::isfinite(s.gain) || !std::isfinite(s.brightness))
    return "gain and brightness must be finite";
  if (s.bits < 1 || s.bits > 16) return "bits must be between 1 and 16";
  return {};
}

ToneImage apply_transfer_function(const ToneImage& in, int kw, int kh,
                                  const std::vector<double>& weights) {
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<float> w(weights.size());
  std::transform(weights.begin(), weights.end(), w.begin(),
                 [sum](double x) { return static_cast<float>(x / sum); });
  const int rx = kw / 2, ry = kh / 2;
  ToneImage out(in.width, in.height);
  // Rows padded by repeating the border element, so the inner loop has no branches.
  std::vector<float> padded(static_cast<std::size_t>(in.width + 2 * rx));
  std::vector<float> acc(static_cast<std::size_t>(in.width));
  for (int y = 0; y < in.height; ++y) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int j = 0; j < kh; ++j) {
      const int sy = std::clamp(y + j - ry, 0, in.height - 1);
      const float* src = in.row(sy);
      std::copy(src, src + in.width, padded.begin() + rx);
      std::fill(padded.begin(), padded.begin() + rx, src[0]);
      std::fill(padded.end() - rx, padded.end(), src[in.width - 1]);
      for (int i = 0; i < kw; ++i) {
        const float wi = w[static_cast<std::size_t>(j * kw + i)];
        if (wi == 0.0f) continue;
        const float* p = padded.data() + i;
        for (int x = 0; x < in.width; ++x) acc[static_cast<std::size_t>(x)] += wi * p[x];
      }
    }
    std::copy(acc.begin(), acc.end(), out.row(y));
  }
  return out;
}

void apply_sensitivity_pattern(ToneImage& image, const std::vector<double>& gains) {
  for (int y = 0; y < image.height; ++y) {
    const auto g = static_cast<float>(gains[static_cast<std::size_t>(y) % gains.size()]);
    float* row = image.row(y);
    for (int x = 0; x < image.width; ++x) row[x] *= g;
  }
}

void add_noise(ToneImage& image, double noise_percent, std::uint64_t seed, int frame) {
  if (noise_percent <= 0.0) return;
  const double sigma = noise_percent / 100.0 * 255.0;
  for (std::size_t i = 0; i < image.size(); ++i)
    image.pixels[i] += static_cast<float>(
        sigma * random_normal(seed, static_cast<std::uint64_t>(frame), i));
}

DisplayImage quantize(const ToneImage& image, double gain, double brightness, int bits) {
  DisplayImage out{Image<std::uint16_t>(image.width, image.height), bits};
  const double levels = std::ldexp(1.0, bits);
  for (std::size_t i = 0; i < image.size(); ++i) {
    const double v = std::clamp(gain * image.pixels[i] + brightness, 0.0, 255.0);
    const double level = std::min(std::floor(v / 256.0 * levels), levels - 1.0);
    out.levels.pixels[i] = static_cast<std::uint16_t>(level);
  }
  return out;
}

DisplayImage run_frame4(const ToneImage& tones, const SensorSettings& s, std::uint64_t seed,
                        int frame) {
  ToneImage signal = apply_transfer_function(tones, s.kernel_width, s.kernel_height, s.kernel);
  apply_sensitivity_pattern(signal, s.line_gains);
  add_noise(signal, s.noise_percent, seed, frame);
  return quantize(signal, s.gain, s.brightness, s.bits);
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
  s.preset = std::string(name);
  if (name == "visual") {
    // defaults: 1×1 kernel, no pattern, no noise, unit gain
  } else if (name == "flir") {
    s.kernel_width = s.kernel_height = 5;
    s.kernel = seed_5x5_weights();
    s.line_gains = seed_sensitivity_pattern();
    s.noise_percent = 25.0;
  } else if (name == "llltv") {
    s.kernel_width = s.kernel_height = 5;
    s.kernel = seed_5x5_weights();
    s.noise_percent = 10.0;
  } else {
    return false;
  }
  out = s;
  return true;
}

std::vector<std::string_view> sensor_preset_names() { return {"visual", "flir", "llltv"}; }

}  // namespace aeoss
