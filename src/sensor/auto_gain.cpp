#include "sensor/auto_gain.hpp"

#include <algorithm>
#include <cmath>

namespace aeoss {

ToneHistogram tone_histogram(const ToneImage& tones) {
  ToneHistogram h;
  constexpr float scale = ToneHistogram::bins / 256.0f;
  for (float v : tones.pixels) {
    const float b = std::clamp(v * scale, 0.0f, static_cast<float>(ToneHistogram::bins - 1));
    ++h.counts[static_cast<std::size_t>(b)];
  }
  h.total = tones.size();
  return h;
}

double tone_percentile(const ToneHistogram& h, double percent) {
  if (h.total == 0) return 0.0;
  const double target = std::clamp(percent, 0.0, 100.0) / 100.0 * static_cast<double>(h.total);
  double below = 0.0;
  for (int b = 0; b < ToneHistogram::bins; ++b) {
    const auto c = static_cast<double>(h.counts[static_cast<std::size_t>(b)]);
    if (c > 0.0 && below + c >= target)
      return (b + (target - below) / c) * (256.0 / ToneHistogram::bins);
    below += c;
  }
  return 256.0;
}

ToneRange window_range(const std::vector<const ToneHistogram*>& window, double low_percent,
                       double high_percent) {
  ToneRange r{0.0, 0.0};
  for (const ToneHistogram* h : window) {
    r.low += tone_percentile(*h, low_percent);
    r.high += tone_percentile(*h, high_percent);
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, window.size()));
  r.low /= n;
  r.high /= n;
  return r;
}

void gain_for_range(const ToneRange& range, double& gain, double& brightness) {
  const double width = std::max(1.0, range.high - range.low);
  gain = 255.0 / width;
  brightness = -gain * range.low;
}

}  // namespace aeoss
