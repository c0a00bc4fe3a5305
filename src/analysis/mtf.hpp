#pragma once
/// The modulation transfer function of Frame 4's transfer function: the magnitude of
/// the two-dimensional Fourier transform of its (normalized) kernel, by a direct DFT of
/// the small kernel. Along the horizontal axis, at f cycles per element,
///     MTF_h(f) = | Σ_x c_x · exp(−2πi f x) |,   c_x = Σ_y w(x, y)   (column sums),
/// and vertically with the row sums; 1 at f = 0 (the weights sum to 1). The
/// frequency in cycles per milliradian is f over the element's angular size in
/// milliradians. Nyquist is 0.5 cycles per element. A uniform kernel of n elements has
/// MTF(f) = |sin(π f n) / (n sin(π f))| (the sampled sinc). The element's own
/// aperture and the display are not included: this is the transfer function alone.
#include <nlohmann/json.hpp>
#include <vector>

#include "sensor/kernel.hpp"

namespace aeoss {

/// MTF of `kernel` at `f` cycles per element, horizontally or vertically.
double kernel_mtf(const Kernel& kernel, double f, bool horizontal);

struct MtfCurve {
  std::vector<double> frequency;                      ///< cycles per element, 0 … 0.5
  std::vector<double> horizontal;                     ///< MTF at each frequency, across the lines
  std::vector<double> vertical;                       ///< down the lines
  double element_mrad_h = 0.0, element_mrad_v = 0.0;  ///< element size, milliradians
  double nyquist_h = 0.0, nyquist_v = 0.0;            ///< MTF at 0.5 cycles per element
  int kernel_width = 1, kernel_height = 1;
};

/// The curve at `samples` frequencies evenly from 0 to Nyquist.
MtfCurve mtf_curve(const Kernel& kernel, ElementSize element, int samples = 51);

/// `{kernel: [w, h], element_mrad: [h, v], nyquist_cycles_per_mrad: [h, v],
///   mtf_at_nyquist: [h, v], cycles_per_element: [...], cycles_per_mrad_h: [...],
///   cycles_per_mrad_v: [...], horizontal: [...], vertical: [...]}`.
nlohmann::json mtf_json(const MtfCurve& curve);

}  // namespace aeoss
