#include "raycast/embree_geometry.hpp"

#include <stdexcept>

namespace aeoss {

RTCGeometry new_face_geometry(RTCDevice device, const Environment& env, const dvec3& anchor,
                              std::vector<std::uint32_t>& triangle_face) {
  std::size_t triangles = 0;
  for (const Face& f : env.faces) triangles += f.vertices.size() - 2;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), env.vertices.size()));
  for (std::size_t i = 0; i < env.vertices.size(); ++i) {
    const dvec3 p = env.vertices[i] - anchor;  // relative in double, then float
    vertices[3 * i + 0] = static_cast<float>(p.x);
    vertices[3 * i + 1] = static_cast<float>(p.y);
    vertices[3 * i + 2] = static_cast<float>(p.z);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
  std::size_t t = 0;
  triangle_face.reserve(triangle_face.size() + triangles);
  for (std::uint32_t f = 0; f < env.faces.size(); ++f) {
    const auto& v = env.faces[f].vertices;
    for (std::size_t k = 1; k + 1 < v.size(); ++k, ++t) {
      indices[3 * t + 0] = v[0];
      indices[3 * t + 1] = v[k];
      indices[3 * t + 2] = v[k + 1];
      triangle_face.push_back(f);
    }
  }
  return geom;
}

void commit_scene(RTCDevice device, RTCScene scene, RTCGeometry geom) {
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);  // the scene holds it now
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: building the scene failed");
}

}  // namespace aeoss
