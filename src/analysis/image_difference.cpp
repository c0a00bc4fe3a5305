#include "analysis/image_difference.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sensor/kernel.hpp"

namespace aeoss {

namespace {

Kernel ssim_window() {
  constexpr int side = 11;
  constexpr double sigma = 1.5;
  std::vector<double> g(side), w(side * side);
  for (int i = 0; i < side; ++i)
    g[static_cast<std::size_t>(i)] = std::exp(-0.5 * ((i - 5) / sigma) * ((i - 5) / sigma));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      w[static_cast<std::size_t>(j * side + i)] =
          g[static_cast<std::size_t>(j)] * g[static_cast<std::size_t>(i)];
  return kernel_from_weights(side, side, w);
}

Image<float> product(const Image<float>& a, const Image<float>& b) {
  Image<float> p(a.width, a.height);
  for (std::size_t i = 0; i < a.size(); ++i) p.pixels[i] = a.pixels[i] * b.pixels[i];
  return p;
}

}  // namespace

ImageDifference compare_images(const Image<float>& a, const Image<float>& b, double threshold) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("the images differ in size (" + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                                std::to_string(b.height) + ")");
  ImageDifference d;
  double sum2 = 0.0;
  std::size_t over = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::abs(static_cast<double>(a.pixels[i]) - b.pixels[i]);
    sum2 += e * e;
    d.max_difference = std::max(d.max_difference, e);
    if (e > threshold) ++over;
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, a.size()));
  const double mse = sum2 / n;
  d.rmse = std::sqrt(mse);
  d.psnr =
      mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  d.share_over_threshold = static_cast<double>(over) / n;

  const Kernel window = ssim_window();
  const Image<float> ma = convolve(a, window), mb = convolve(b, window);
  const Image<float> saa = convolve(product(a, a), window), sbb = convolve(product(b, b), window),
                     sab = convolve(product(a, b), window);
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double ssim = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double mx = ma.pixels[i], my = mb.pixels[i];
    const double vx = saa.pixels[i] - mx * mx, vy = sbb.pixels[i] - my * my,
                 cxy = sab.pixels[i] - mx * my;
    ssim += (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
  }
  d.ssim = ssim / n;
  return d;
}

}  // namespace aeoss
