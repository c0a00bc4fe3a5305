#include "raycast/flicker.hpp"

#include <cmath>
#include <stdexcept>

namespace aeoss {

Flicker measure_flicker(const std::vector<ToneImage>& method, const std::vector<ToneImage>& reference,
                        const FlickerOptions& options) {
  if (method.size() != reference.size())
    throw std::invalid_argument("measure_flicker: the sequences differ in length");
  for (std::size_t k = 0; k < method.size(); ++k)
    if (method[k].width != reference[0].width || method[k].height != reference[0].height ||
        reference[k].width != reference[0].width || reference[k].height != reference[0].height)
      throw std::invalid_argument("measure_flicker: the images differ in size");
  Flicker out;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < method.size(); ++k) {
    ++out.frame_pairs;
    for (std::size_t i = 0; i < method[k].size(); ++i) {
      const double content = std::abs(reference[k + 1].pixels[i] - reference[k].pixels[i]);
      if (!(content <= options.static_tolerance)) continue;
      const double change = std::abs(method[k + 1].pixels[i] - method[k].pixels[i]);
      ++out.static_elements;
      sum += change;
      out.blinks += change > options.blink_threshold;
    }
  }
  if (out.static_elements > 0) {
    out.flicker = sum / static_cast<double>(out.static_elements);
    out.blink_fraction = static_cast<double>(out.blinks) / static_cast<double>(out.static_elements);
  }
  return out;
}

}  // namespace aeoss
