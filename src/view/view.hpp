#pragma once
/// Frame 2: from the environment, its face tones and a camera to clipped, projected
/// polygons in priority order (nearest first) — the seed's edge control words.
///
/// Per face: cull it if its back is to the sensor; transform its corners into station
/// point coordinates (u boresight, v right, w up; double precision); clip against the
/// near plane u = near and the four window planes |v| <= u·tan_half_h,
/// |w| <= u·tan_half_v (Sutherland–Hodgman, before any division, so corners behind the
/// sensor or with infinite tangents never reach the projection; the cut edges are the
/// seed's pseudo edges); drop it if nothing is left; project to pixel coordinates
///     x = (v/u / tan_half_h + 1) · width / 2,   y = (1 − w/u / tan_half_v) · height / 2
/// (pixel (0,0) top-left, centres at +0.5).
///
/// Priority: objects by layer (solids, then decals, then terrain), then by distance
/// from the sensor to the object's centroid; an object's front faces cannot overlap
/// (convex solids), so their order within the object is free.
#include <cstdint>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"

namespace aeoss {

struct ScreenVertex {
  double x = 0.0;  ///< pixels, right
  double y = 0.0;  ///< pixels, down
};

struct ProjectedPolygon {
  std::vector<ScreenVertex> corners;  ///< convex, in order
  std::uint32_t face = 0;
  std::uint32_t object = 0;
  float tone = 0.0f;
  /// The face's plane in station point coordinates: dot(normal, (u, v, w)) == offset.
  dvec3 normal{0.0};
  double offset = 0.0;
};

struct ViewStats {
  int faces = 0;            ///< faces in the environment
  int kept = 0;             ///< faces that reach the scan stage
  int culled_back = 0;      ///< back to the sensor
  int culled_outside = 0;   ///< nothing left after clipping to the view volume
};

struct View {
  std::vector<ProjectedPolygon> polygons;  ///< priority order, nearest first
  ViewStats stats;
};

/// Station point coordinates (u, v, w) of an ENU point.
dvec3 to_station(const Camera& camera, const dvec3& enu);
/// Pixel position of a station point coordinate with u > 0.
ScreenVertex project(const Camera& camera, const dvec3& station);

View build_view(const Environment& env, const std::vector<float>& face_tones, const Camera& camera);

}  // namespace aeoss
