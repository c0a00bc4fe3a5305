#pragma once
/// Horizontal motion along geodesics on the WGS84 ellipsoid, smoothly blended through
/// waypoints, and heights along the same schedule.
///
/// Leg k runs from waypoint k to k+1 along their geodesic (GeographicLib
/// `GeodesicLine`) at constant ground speed, and its height changes linearly in time.
/// Around each inner waypoint i a window [t_i − τ_i, t_i + τ_i] blends leg i−1 (continued
/// past the waypoint along its geodesic) into leg i (continued back before it) with the
/// quintic smoothstep s(x) = 6x⁵ − 15x⁴ + 10x³: the two points, taken on the ellipsoid,
/// are mixed in Earth-centred coordinates and projected back to the ellipsoid. s and s′
/// vanish at the window's edges and both legs meet at the waypoint, so the path passes
/// through every waypoint at its time and position and velocity are continuous (C1;
/// with s″ = 0 at the edges, C2 wherever the legs are). τ_i is the smaller of the blend
/// time asked for and half of each adjacent leg's duration (the default blend, a
/// negative value, takes the full half). Before the first or after the last waypoint the
/// position holds.
///
/// The mix in Earth-centred coordinates needs the two blended points well within a
/// hemisphere of each other: true of any flight whose legs are shorter than a few
/// thousand kilometres.
///
/// Everything works on latitude and longitude as GeographicLib does, so legs across the
/// antimeridian or over a pole need no special care; longitudes come back in [−180, 180).
#include <memory>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

class GeodesicPath {
 public:
  GeodesicPath() = default;
  /// `times` strictly increasing seconds, one per point; at least one point. Only the
  /// latitude and longitude of `points` are used.
  GeodesicPath(std::vector<double> times, const std::vector<Geodetic>& points, double blend);

  /// The position at time t, with the height interpolated from `heights` (ellipsoidal
  /// metres, one per waypoint) along the same schedule.
  [[nodiscard]] Geodetic at(double t, const std::vector<double>& heights) const;

  /// Geodesic distance of leg k (from point k to k+1), metres.
  [[nodiscard]] double leg_distance(std::size_t k) const;
  /// Half-width of the blend window around point i, seconds (0 at the ends).
  [[nodiscard]] double blend_half_width(std::size_t i) const;
  [[nodiscard]] const std::vector<double>& times() const { return times_; }

 private:
  struct Legs;
  std::vector<double> times_;
  std::vector<double> tau_;
  std::vector<Geodetic> points_;
  std::shared_ptr<const Legs> legs_;
};

/// Geodesic distance between two points on the WGS84 ellipsoid, metres.
double geodesic_distance(const Geodetic& a, const Geodetic& b);

/// Earth-centred, Earth-fixed coordinates of a geodetic point, metres.
dvec3 to_ecef(const Geodetic& g);

}  // namespace aeoss
