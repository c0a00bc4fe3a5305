#pragma once
/// The environment's faces as one Embree triangle geometry, shared by the ray casters
/// (raycast.cpp, packet_cast.cpp). Private to src/raycast/.
#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

/// A new, uncommitted triangle geometry on `device`: every face fanned from its first
/// vertex, the vertices as float metres about `anchor` (the difference taken in double).
/// `triangle_face` receives, per Embree primitive id, the face index.
RTCGeometry new_face_geometry(RTCDevice device, const Environment& env, const dvec3& anchor,
                              std::vector<std::uint32_t>& triangle_face);

/// Commits `geom`, attaches it to `scene` (which then holds it) and commits the scene;
/// throws std::runtime_error when Embree reports an error.
void commit_scene(RTCDevice device, RTCScene scene, RTCGeometry geom);

}  // namespace aeoss
