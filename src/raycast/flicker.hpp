#pragma once
/// Temporal stability as a number: how much a rendering changes from frame to frame
/// where the scene's content does not.
///
/// Given a method's tone images M_1 … M_K of a sequence and reference tone images
/// R_1 … R_K of the same frames — the supersampled ray-cast tone (raycast.hpp) at a
/// high N×N, which integrates each element's content over its area — an element p of
/// the frame pair (k, k+1) is *static* when |R_{k+1}(p) − R_k(p)| <= static_tolerance:
/// the part of the scene it covers, weighted by area, has not changed. Over all static
/// (k, p):
///   flicker        = mean |M_{k+1}(p) − M_k(p)|                    (tone levels, 0–255)
///   blink_fraction = fraction with |M_{k+1}(p) − M_k(p)| > blink_threshold
///   blinks         = their number.
/// A renderer that tracks the content gives flicker near 0 and no blinks; point
/// sampling of sub-element detail (scaffolding seen from afar) switches whole elements
/// between the member's tone and the background's as an edge crosses the element
/// centre, and blinks. Images must share one size; a sequence of fewer than two frames
/// has no pairs and no flicker.
#include <cstddef>
#include <vector>

#include "core/image.hpp"

namespace aeoss {

struct FlickerOptions {
  double static_tolerance = 2.0;  ///< tone levels of reference change still "static"
  double blink_threshold = 8.0;   ///< tone levels of change counted as a blink
};

struct Flicker {
  double flicker = 0.0;
  double blink_fraction = 0.0;
  std::size_t blinks = 0;
  std::size_t static_elements = 0;  ///< static (k, p) over all frame pairs
  std::size_t frame_pairs = 0;
};

/// Measures a sequence one frame at a time, keeping only the previous frame.
class FlickerMeter {
 public:
  explicit FlickerMeter(FlickerOptions options = {}) : options_(options) {}
  /// The next frame's method and reference images. Throws std::invalid_argument if
  /// their size differs from each other's or from the previous frame's.
  void add(const ToneImage& method, const ToneImage& reference);
  [[nodiscard]] Flicker result() const;

 private:
  FlickerOptions options_;
  ToneImage previous_method_, previous_reference_;
  bool started_ = false;
  double sum_ = 0.0;
  Flicker counts_;
};

/// The whole sequence at once. Throws std::invalid_argument if the sequences differ in
/// length or image size.
Flicker measure_flicker(const std::vector<ToneImage>& method,
                        const std::vector<ToneImage>& reference,
                        const FlickerOptions& options = {});

}  // namespace aeoss
