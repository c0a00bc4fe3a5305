#pragma once
/// How discernible two display images are — the seed's question "would a cheaper
/// transfer function be noticed?" answered with numbers. Values are on the 0–255
/// scale:
///
///  - `rmse`: root mean square difference;
///  - `psnr`: 10·log10(255² / mean square difference), dB (infinite for identical images);
///  - `ssim`: mean structural similarity (Wang et al. 2004: 11 × 11 Gaussian window,
///    σ = 1.5, K1 = 0.01, K2 = 0.03, edges extended by repeating the border; 1: identical);
///  - `max_difference`: the largest absolute difference;
///  - `share_over_threshold`: fraction of pixels differing by more than `threshold`.
#include "core/image.hpp"

namespace aeoss {

struct ImageDifference {
  double rmse = 0.0;
  double psnr = 0.0;
  double ssim = 1.0;
  double max_difference = 0.0;
  double share_over_threshold = 0.0;
};

/// The images must have the same size (throws std::invalid_argument otherwise).
ImageDifference compare_images(const Image<float>& a, const Image<float>& b, double threshold);

}  // namespace aeoss
