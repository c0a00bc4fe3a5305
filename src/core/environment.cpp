#include "core/environment.hpp"

#include <algorithm>
#include <cmath>

namespace aeoss {

double HeightField::height_at(double east, double north) const {
  if (heights.empty()) return 0.0;
  const double gx = std::clamp((east - west) / spacing, 0.0, static_cast<double>(columns - 1));
  const double gy = std::clamp((north - south) / spacing, 0.0, static_cast<double>(rows - 1));
  const int x0 = std::min(static_cast<int>(gx), std::max(columns - 2, 0));
  const int y0 = std::min(static_cast<int>(gy), std::max(rows - 2, 0));
  const int x1 = std::min(x0 + 1, columns - 1), y1 = std::min(y0 + 1, rows - 1);
  const double fx = gx - x0, fy = gy - y0;
  auto h = [&](int x, int y) { return heights[static_cast<std::size_t>(y * columns + x)]; };
  return (h(x0, y0) * (1 - fx) + h(x1, y0) * fx) * (1 - fy) +
         (h(x0, y1) * (1 - fx) + h(x1, y1) * fx) * fy;
}

}  // namespace aeoss
