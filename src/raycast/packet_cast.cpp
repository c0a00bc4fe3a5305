#include "raycast/packet_cast.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "raycast/embree_geometry.hpp"
#include "raycast/raycast.hpp"

namespace aeoss {

namespace {
constexpr int block = 4;  // a packet: block × block elements
constexpr int lanes = block * block;
}  // namespace

/// Owns the Embree device and scene.
struct PacketCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  dvec3 anchor{0.0};
  std::vector<std::uint32_t> triangle_face;  ///< Embree primID -> face index

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

PacketCaster::PacketCaster(const Environment& env) : impl_(std::make_unique<Impl>()) {
  impl_->anchor = default_anchor(env);
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);

  RTCGeometry geom = new_face_geometry(impl_->device, env, impl_->anchor, impl_->triangle_face);
  commit_scene(impl_->device, impl_->scene, geom);
}

PacketCaster::~PacketCaster() = default;

void PacketCaster::cast(const Camera& camera, FaceIdImage& face, DepthImage& depth) const {
  const int w = camera.width, h = camera.height;
  const float inf = std::numeric_limits<float>::infinity();
  face = FaceIdImage(w, h, no_face);
  depth = DepthImage(w, h, inf);
  const dvec3 origin = camera.position - impl_->anchor;
  const dvec3 u = camera.axes[0], v = camera.axes[1], up = camera.axes[2];
  const auto tnear = static_cast<float>(camera.near);  // t is u: the near plane
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[lanes];
  alignas(64) RTCRayHit16 rh;
  float length[lanes];  // distance per unit of u, per lane
  for (int y0 = 0; y0 < h; y0 += block) {
    for (int x0 = 0; x0 < w; x0 += block) {
      for (int i = 0; i < lanes; ++i) {
        const int x = x0 + i % block, y = y0 + i / block;
        valid[i] = x < w && y < h ? -1 : 0;
        // Station point tangents of the element centre; inactive lanes look along u.
        const double sx = valid[i] ? ((x + 0.5) * 2.0 / w - 1.0) * camera.tan_half_h : 0.0;
        const double sy = valid[i] ? (1.0 - (y + 0.5) * 2.0 / h) * camera.tan_half_v : 0.0;
        const dvec3 dir = u + sx * v + sy * up;
        length[i] = static_cast<float>(glm::length(dir));
        rh.ray.org_x[i] = static_cast<float>(origin.x);
        rh.ray.org_y[i] = static_cast<float>(origin.y);
        rh.ray.org_z[i] = static_cast<float>(origin.z);
        rh.ray.dir_x[i] = static_cast<float>(dir.x);
        rh.ray.dir_y[i] = static_cast<float>(dir.y);
        rh.ray.dir_z[i] = static_cast<float>(dir.z);
        rh.ray.tnear[i] = tnear;
        rh.ray.tfar[i] = inf;
        rh.ray.time[i] = 0.0f;
        rh.ray.mask[i] = 0xFFFFFFFFu;
        rh.ray.id[i] = static_cast<unsigned>(i);
        rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->scene, &context, &rh);
      for (int i = 0; i < lanes; ++i) {
        if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        const std::size_t k = face.index(x0 + i % block, y0 + i / block);
        face.pixels[k] = impl_->triangle_face[rh.hit.primID[i]];
        depth.pixels[k] = rh.ray.tfar[i] * length[i];
      }
    }
  }
}

}  // namespace aeoss
