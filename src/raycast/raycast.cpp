#include "raycast/raycast.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aeoss {

/// Owns the Embree device and scene; the environment's faces are copied in, so the
/// caster does not depend on the Environment outliving it.
struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::uint32_t> triangle_face;  ///< Embree primID -> face index
  std::vector<vec3> face_normal;             ///< outward normals, for back-face rejection

  /// Rejects hits on back faces. The geometry's user pointer is the caster's Impl.
  static void reject_back_faces(const RTCFilterFunctionNArguments* args) {
    const auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
      if (args->valid[i] != -1) continue;
      const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
      const vec3& n = impl->face_normal[impl->triangle_face[prim]];
      const vec3 d(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                   RTCRayN_dir_z(args->ray, args->N, i));
      if (glm::dot(n, d) >= 0.0f) args->valid[i] = 0;
    }
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(const Environment& env) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);

  std::size_t triangles = 0;
  for (const Face& f : env.faces) triangles += f.vertices.size() - 2;

  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), env.vertices.size()));
  for (std::size_t i = 0; i < env.vertices.size(); ++i) {
    vertices[3 * i + 0] = static_cast<float>(env.vertices[i].x);
    vertices[3 * i + 1] = static_cast<float>(env.vertices[i].y);
    vertices[3 * i + 2] = static_cast<float>(env.vertices[i].z);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
  std::size_t t = 0;
  for (std::uint32_t f = 0; f < env.faces.size(); ++f) {
    const auto& v = env.faces[f].vertices;
    for (std::size_t k = 1; k + 1 < v.size(); ++k, ++t) {
      indices[3 * t + 0] = v[0];
      indices[3 * t + 1] = v[k];
      indices[3 * t + 2] = v[k + 1];
      impl_->triangle_face.push_back(f);
    }
    impl_->face_normal.push_back(vec3(env.faces[f].normal));
  }
  rtcSetGeometryUserData(geom, impl_.get());
  rtcSetGeometryIntersectFilterFunction(geom, Impl::reject_back_faces);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);  // the scene holds it now
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: building the scene failed");
}

RayCaster::~RayCaster() = default;

Visibility RayCaster::cast(const Camera& camera) const {
  Visibility out{FaceIdImage(camera.width, camera.height, no_face),
                 DepthImage(camera.width, camera.height, std::numeric_limits<float>::infinity())};
  const dvec3 u = camera.axes[0], v = camera.axes[1], w = camera.axes[2];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (int y = 0; y < camera.height; ++y) {
    const double sy = (1.0 - (y + 0.5) * 2.0 / camera.height) * camera.tan_half_v;
    for (int x = 0; x < camera.width; ++x) {
      const double sx = ((x + 0.5) * 2.0 / camera.width - 1.0) * camera.tan_half_h;
      const dvec3 dir = u + sx * v + sy * w;  // length: distance per unit of u
      RTCRayHit rh{};
      rh.ray.org_x = static_cast<float>(camera.position.x);
      rh.ray.org_y = static_cast<float>(camera.position.y);
      rh.ray.org_z = static_cast<float>(camera.position.z);
      rh.ray.dir_x = static_cast<float>(dir.x);
      rh.ray.dir_y = static_cast<float>(dir.y);
      rh.ray.dir_z = static_cast<float>(dir.z);
      rh.ray.tnear = static_cast<float>(camera.near);  // t is u: the near plane
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = 0xFFFFFFFFu;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(impl_->scene, &context, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      const std::size_t k = out.face.index(x, y);
      out.face.pixels[k] = impl_->triangle_face[rh.hit.primID];
      out.depth.pixels[k] = static_cast<float>(rh.ray.tfar * glm::length(dir));
    }
  }
  return out;
}

double face_agreement(const FaceIdImage& a, const FaceIdImage& b) {
  if (a.size() != b.size() || a.size() == 0) return 0.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a.pixels[i] == b.pixels[i];
  return static_cast<double>(same) / static_cast<double>(a.size());
}

}  // namespace aeoss
