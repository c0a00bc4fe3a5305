#include "raycast/flicker.hpp"

#include <cmath>
#include <stdexcept>

namespace aeoss {

void FlickerMeter::add(const ToneImage& method, const ToneImage& reference) {
  if (method.width != reference.width || method.height != reference.height ||
      (started_ &&
       (method.width != previous_method_.width || method.height != previous_method_.height)))
    throw std::invalid_argument("measure_flicker: the images differ in size");
  if (started_) {
    ++counts_.frame_pairs;
    for (std::size_t i = 0; i < method.size(); ++i) {
      const double content = std::abs(reference.pixels[i] - previous_reference_.pixels[i]);
      if (!(content <= options_.static_tolerance)) continue;
      const double change = std::abs(method.pixels[i] - previous_method_.pixels[i]);
      ++counts_.static_elements;
      sum_ += change;
      counts_.blinks += change > options_.blink_threshold;
    }
  }
  previous_method_ = method;
  previous_reference_ = reference;
  started_ = true;
}

Flicker FlickerMeter::result() const {
  Flicker out = counts_;
  if (out.static_elements > 0) {
    out.flicker = sum_ / static_cast<double>(out.static_elements);
    out.blink_fraction = static_cast<double>(out.blinks) / static_cast<double>(out.static_elements);
  }
  return out;
}

Flicker measure_flicker(const std::vector<ToneImage>& method,
                        const std::vector<ToneImage>& reference, const FlickerOptions& options) {
  if (method.size() != reference.size())
    throw std::invalid_argument("measure_flicker: the sequences differ in length");
  FlickerMeter meter(options);
  for (std::size_t k = 0; k < method.size(); ++k) meter.add(method[k], reference[k]);
  return meter.result();
}

}  // namespace aeoss
