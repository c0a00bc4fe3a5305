#include "analysis/mtf.hpp"

#include <cmath>
#include <complex>

namespace aeoss {

double kernel_mtf(const Kernel& k, double f, bool horizontal) {
  const int n = horizontal ? k.width : k.height;
  std::complex<double> sum = 0.0;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    double line = 0.0;  // the kernel summed across the other axis
    for (int j = 0; j < (horizontal ? k.height : k.width); ++j)
      line += static_cast<double>(
          k.weights[static_cast<std::size_t>(horizontal ? j * k.width + i : i * k.width + j)]);
    total += line;
    // About the kernel's centre: the phase does not change the magnitude.
    const double x = i - (n - 1) / 2.0;
    sum += line * std::exp(std::complex<double>(0.0, -2.0 * M_PI * f * x));
  }
  return std::abs(sum) / total;
}

MtfCurve mtf_curve(const Kernel& kernel, ElementSize element, int samples) {
  MtfCurve c;
  constexpr double mrad_per_arcmin = M_PI / (180.0 * 60.0) * 1000.0;
  c.element_mrad_h = element.horizontal_arcmin * mrad_per_arcmin;
  c.element_mrad_v = element.vertical_arcmin * mrad_per_arcmin;
  c.kernel_width = kernel.width;
  c.kernel_height = kernel.height;
  for (int i = 0; i < samples; ++i) {
    const double f = samples > 1 ? 0.5 * i / (samples - 1) : 0.0;
    c.frequency.push_back(f);
    c.horizontal.push_back(kernel_mtf(kernel, f, true));
    c.vertical.push_back(kernel_mtf(kernel, f, false));
  }
  c.nyquist_h = kernel_mtf(kernel, 0.5, true);
  c.nyquist_v = kernel_mtf(kernel, 0.5, false);
  return c;
}

nlohmann::json mtf_json(const MtfCurve& c) {
  std::vector<double> mrad_h, mrad_v;
  for (double f : c.frequency) {
    mrad_h.push_back(f / c.element_mrad_h);
    mrad_v.push_back(f / c.element_mrad_v);
  }
  return {{"kernel", {c.kernel_width, c.kernel_height}},
          {"element_mrad", {c.element_mrad_h, c.element_mrad_v}},
          {"nyquist_cycles_per_mrad", {0.5 / c.element_mrad_h, 0.5 / c.element_mrad_v}},
          {"mtf_at_nyquist", {c.nyquist_h, c.nyquist_v}},
          {"cycles_per_element", c.frequency},
          {"cycles_per_mrad_h", mrad_h},
          {"cycles_per_mrad_v", mrad_v},
          {"horizontal", c.horizontal},
          {"vertical", c.vertical}};
}

}  // namespace aeoss
