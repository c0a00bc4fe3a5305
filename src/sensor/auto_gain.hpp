#pragma once
/// Automatic gain with temporal smoothing. A frame's tone histogram (of Frame 3's
/// tones, before any sensor effect, so it is the same whatever the sensor settings)
/// gives its tone range between two percentiles. The range used for frame n is the
/// plain average of the ranges of frames max(1, n − window + 1) … n, and the display
/// gain maps it onto black … white. So the gain is a pure function of the frame
/// number (any frame range or split gives the same frames), a scene change moves the
/// gain linearly over `window` frames instead of in one jump, and a small bright
/// object entering the view moves a percentile little: the gain does not pump.
#include <array>
#include <cstdint>
#include <vector>

#include "core/image.hpp"

namespace aeoss {

/// Counts of tones in 1024 bins over [0, 256) (values outside fall in the end bins).
struct ToneHistogram {
  static constexpr int bins = 1024;
  std::array<std::uint32_t, bins> counts{};
  std::uint64_t total = 0;
};

struct ToneRange {
  double low = 0.0;
  double high = 255.0;
};

ToneHistogram tone_histogram(const ToneImage& tones);
/// The tone below which `percent` % of the elements lie (linear within a bin).
double tone_percentile(const ToneHistogram& histogram, double percent);
/// The average of the frames' ranges between the two percentiles.
ToneRange window_range(const std::vector<const ToneHistogram*>& window, double low_percent,
                       double high_percent);
/// Gain and brightness putting `range` onto 0 … 255 (a range narrower than one tone
/// is widened to one, so a flat scene is not amplified without bound).
void gain_for_range(const ToneRange& range, double& gain, double& brightness);
/// The first frame of frame n's window.
inline int window_start(int frame, int window) {
  return frame - window + 1 < 1 ? 1 : frame - window + 1;
}

}  // namespace aeoss
