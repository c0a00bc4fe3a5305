#include "flight/geodesic_path.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>
#include <algorithm>
#include <cmath>

namespace aeoss {

struct GeodesicPath::Legs {
  std::vector<GeographicLib::GeodesicLine> lines;
  std::vector<double> distances;
};

namespace {

double smootherstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

}  // namespace

GeodesicPath::GeodesicPath(std::vector<double> times, const std::vector<Geodetic>& points,
                           double blend)
    : times_(std::move(times)) {
  points_ = points;
  auto legs = std::make_shared<Legs>();
  const auto& geod = GeographicLib::Geodesic::WGS84();
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    legs->lines.push_back(
        geod.InverseLine(points[k].lat, points[k].lon, points[k + 1].lat, points[k + 1].lon));
    legs->distances.push_back(legs->lines.back().Distance());
  }
  tau_.assign(times_.size(), 0.0);
  for (std::size_t i = 1; i + 1 < times_.size(); ++i) {
    const double half = 0.5 * std::min(times_[i] - times_[i - 1], times_[i + 1] - times_[i]);
    tau_[i] = blend < 0.0 ? half : std::min(blend, half);
  }
  legs_ = std::move(legs);
}

double GeodesicPath::leg_distance(std::size_t k) const { return legs_->distances.at(k); }
double GeodesicPath::blend_half_width(std::size_t i) const { return tau_.at(i); }

Geodetic GeodesicPath::at(double t, const std::vector<double>& heights) const {
  const std::size_t n = times_.size();
  if (n == 1) return {points_[0].lat, points_[0].lon, heights[0]};  // a still camera
  t = std::clamp(t, times_.front(), times_.back());
  // Leg k with times_[k] <= t <= times_[k+1].
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = std::min(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - times_.begin() - 1, 0)), n - 2);

  const auto on_leg = [&](std::size_t j, double time) {
    const double f = (time - times_[j]) / (times_[j + 1] - times_[j]);
    Geodetic g = points_[j];  // exact at the waypoint's own time
    if (f != 0.0) legs_->lines[j].Position(legs_->distances[j] * f, g.lat, g.lon);
    g.height = heights[j] + (heights[j + 1] - heights[j]) * f;
    return g;
  };

  std::size_t blended = 0;  // the waypoint whose window t lies in; 0: none
  if (k > 0 && t < times_[k] + tau_[k])
    blended = k;
  else if (k + 2 < n && t > times_[k + 1] - tau_[k + 1])
    blended = k + 1;
  if (blended == 0) return on_leg(k, t);

  const std::size_t i = blended;
  const Geodetic a = on_leg(i - 1, t), b = on_leg(i, t);
  const double s = smootherstep((t - (times_[i] - tau_[i])) / (2.0 * tau_[i]));
  // Mix on the ellipsoid's surface in Earth-centred coordinates, then project back.
  const auto& earth = GeographicLib::Geocentric::WGS84();
  dvec3 pa, pb;
  earth.Forward(a.lat, a.lon, 0.0, pa.x, pa.y, pa.z);
  earth.Forward(b.lat, b.lon, 0.0, pb.x, pb.y, pb.z);
  const dvec3 p = pa + (pb - pa) * s;
  Geodetic g;
  double h = 0.0;
  earth.Reverse(p.x, p.y, p.z, g.lat, g.lon, h);
  g.height = a.height + (b.height - a.height) * s;
  return g;
}

double geodesic_distance(const Geodetic& a, const Geodetic& b) {
  double s12 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat, a.lon, b.lat, b.lon, s12);
  return s12;
}

dvec3 to_ecef(const Geodetic& g) {
  dvec3 p;
  GeographicLib::Geocentric::WGS84().Forward(g.lat, g.lon, g.height, p.x, p.y, p.z);
  return p;
}

}  // namespace aeoss
