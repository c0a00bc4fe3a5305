#include "core/environment.hpp"

#include <algorithm>
#include <cmath>

namespace aeoss {

double HeightField::height_at(double east, double north) const {
  if (heights.empty()) return 0.0;
  // Grid coordinates clamped to the grid; written so that NaN (and ±inf) clamp too (to
  // the south-west edge, resp. the nearer edge): std::clamp passes NaN through, and
  // converting NaN or a value beyond int's range to int is undefined. The readers reject
  // non-finite and far coordinates; this keeps every index inside the grid regardless.
  auto grid = [](double v, int count) {
    return v > 0.0 ? std::min(v, static_cast<double>(count - 1)) : 0.0;
  };
  const double gx = grid((east - west) / spacing, columns);
  const double gy = grid((north - south) / spacing, rows);
  const int x0 = std::min(static_cast<int>(gx), std::max(columns - 2, 0));
  const int y0 = std::min(static_cast<int>(gy), std::max(rows - 2, 0));
  const int x1 = std::min(x0 + 1, columns - 1), y1 = std::min(y0 + 1, rows - 1);
  const double fx = gx - x0, fy = gy - y0;
  auto h = [&](int x, int y) {
    return heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(columns) +
                   static_cast<std::size_t>(x)];
  };
  return (h(x0, y0) * (1 - fx) + h(x1, y0) * fx) * (1 - fy) +
         (h(x0, y1) * (1 - fx) + h(x1, y1) * fx) * fy;
}

}  // namespace aeoss
