#pragma once
/// Frame 4's transfer function: every element becomes the weighted sum of the tones
/// around it. A kernel comes from one of three descriptions (`TransferFunction`):
///
///  - explicit weights, any odd width × height (the seed's "array, and the weight of
///    each member");
///  - a two-dimensional Gaussian from its angular size of significant return. The
///    element size is handed in explicitly (Frame 4 never sees the camera): 4° × 3°
///    over 640 × 480 is 0.375′ per element. The support along an axis is the smallest
///    odd number of elements covering the size (2.5′ → 6.67 → 7 elements, 1.85′ →
///    4.93 → 5), and the size spans ±2σ (the return there has fallen to e⁻² ≈ 13.5 %
///    of its peak), so σ = size / 4. Weights are sampled at element centres;
///  - uniform weights over an odd width × height.
///
/// Weights are normalized by their sum, so a flat field is preserved. Image edges
/// are extended by repeating the border element. A kernel that is an outer product
/// of a column and a row (Gaussian, uniform, and any explicit weights that happen to
/// be) runs as two one-dimensional passes, the separable fast path.
#include <optional>
#include <string>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

/// The angular size of one display element, arcminutes.
struct ElementSize {
  double horizontal_arcmin = 0.0;
  double vertical_arcmin = 0.0;
};

/// The largest kernel side accepted, elements.
inline constexpr int max_kernel_side = 99;

struct Kernel {
  int width = 1;
  int height = 1;
  std::vector<float> weights{1.0f};  ///< normalized, row-major
  std::vector<float> row;  ///< separable factors (normalized): weight(i, j) = column[j] * row[i];
  std::vector<float> column;  ///< both empty when the kernel is not separable
  [[nodiscard]] bool separable() const { return !row.empty(); }
};

/// Elements a Gaussian of `size_arcmin` covers: the smallest odd count ≥ size / element.
int gaussian_support(double size_arcmin, double element_arcmin);

/// What is wrong with a transfer function, and the key of its kernel table it concerns
/// ("width", "height", "weights", "uniform" or "gaussian"). The one place the kernel's
/// rules are written: readers locate the problem at that key.
struct KernelProblem {
  std::string key;
  std::string message;
};

/// The kernel's problem for this element size (an element size of 0 checks the form
/// alone), if it has one.
std::optional<KernelProblem> kernel_problem(const TransferFunction& transfer, ElementSize element);

/// What is wrong with a transfer function for this element size, or an empty string.
std::string validate(const TransferFunction& transfer, ElementSize element);

/// The kernel of a valid transfer function (see `validate`).
Kernel make_kernel(const TransferFunction& transfer, ElementSize element);
/// A kernel of explicit weights (positive sum), its separable factors found when they exist.
Kernel kernel_from_weights(int width, int height, const std::vector<double>& weights);

/// A kernel that is not separable, as the full sum runs it: folded top to bottom when its
/// weights are symmetric that way (input lines j and height − 1 − j are added before
/// they are weighted), and with mirrored columns sharing their sums when symmetric left
/// to right. Exact equality of weights decides; the folding changes the order of
/// additions, not the weights.
struct FullSum {
  int width = 1;  ///< the kernel's
  int height = 1;
  bool fold = false;
  int lines = 1;               ///< input lines weighted after folding
  int columns = 1;             ///< distinct columns
  std::vector<float> weights;  ///< lines × columns, row-major
  std::vector<int> column_of;  ///< the distinct column of each kernel column
};
FullSum full_sum(const Kernel& kernel);

/// The transfer function one output line at a time, with no image-sized scratch, so
/// Frame 4 can run line by line: the full sum reads the image's lines in place and keeps
/// one line of sums per distinct kernel column; the separable pass keeps kernel-height
/// input lines (extended at the ends) in a ring. `line` may be called for any y, fastest
/// in increasing order.
class LineConvolver {
 public:
  LineConvolver(const ToneImage& in, const Kernel& kernel, bool allow_separable = true);
  void line(int y, float* out);

 private:
  const ToneImage& in_;
  const Kernel& k_;
  bool separable_;
  FullSum full_;
  int padded_width_;
  std::vector<float> ring_;
  std::vector<int> held_;  ///< which input line (unclamped) each ring slot holds
  std::vector<const float*> rows_;
  std::vector<float> column_sums_;  ///< the separable pass's sums, or the full sum's columns
  /// Elements between the full sum's column lines: the padded width, rounded up to whole
  /// cache lines.
  [[nodiscard]] std::size_t column_stride() const {
    return (static_cast<std::size_t>(padded_width_) + 15) / 16 * 16;
  }
};

/// The transfer function applied to an image; the separable path when the kernel allows.
ToneImage convolve(const ToneImage& in, const Kernel& kernel);
/// The same, always by the full two-dimensional sum (the reference for the fast path).
ToneImage convolve_direct(const ToneImage& in, const Kernel& kernel);

}  // namespace aeoss
