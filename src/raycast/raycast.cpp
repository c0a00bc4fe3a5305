#include "raycast/raycast.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "raycast/embree_geometry.hpp"

namespace aeoss {

namespace {

constexpr int packet_size = 8;  // rtcIntersect8: 4 elements × 2 lines, or 8 sub-samples
constexpr int tile_size = 16;   // elements per side of a tile handed to one task

/// A camera prepared for casting: the ray origin relative to the anchor, and the
/// station point axes. Directions are (1, sx, sy) in station point coordinates, so
/// that a ray's t is its depth along the boresight.
struct RayFrame {
  vec3 origin;
  dvec3 u, v, w;
  const Camera* camera;

  RayFrame(const Camera& c, const dvec3& anchor)
      : origin(c.position - anchor), u(c.axes[0]), v(c.axes[1]), w(c.axes[2]), camera(&c) {}

  /// ENU direction through pixel position (px, py) (pixels; centres at +0.5).
  [[nodiscard]] dvec3 direction(double px, double py) const {
    const double sx = (px * 2.0 / camera->width - 1.0) * camera->tan_half_h;
    const double sy = (1.0 - py * 2.0 / camera->height) * camera->tan_half_v;
    return u + sx * v + sy * w;
  }
};

/// Up to 8 sample positions and what their rays see.
struct Batch {
  int count = 0;
  double px[packet_size]{};
  double py[packet_size]{};
  unsigned face[packet_size]{};
  float distance[packet_size]{};  ///< metres from the sensor; infinity: nothing hit
};

}  // namespace

/// Owns the Embree device and scene; the environment's faces are copied in, so the
/// caster does not depend on the Environment outliving it.
struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  dvec3 anchor{0.0};
  std::vector<std::uint32_t> triangle_face;  ///< Embree primID -> face index
  std::vector<vec3> face_normal;             ///< outward normals, for back-face rejection
  std::vector<dvec3> plane_normal;           ///< ENU planes: dot(plane_normal, p) == plane_offset
  std::vector<double> plane_offset;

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

  void trace(const RayFrame& frame, Batch& b, RayMode mode) const {
    const float inf = std::numeric_limits<float>::infinity();
    const auto tnear = static_cast<float>(frame.camera->near);  // t is u: the near plane
    double length[packet_size];
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (mode == RayMode::single) {
      for (int i = 0; i < b.count; ++i) {
        const dvec3 dir = frame.direction(b.px[i], b.py[i]);
        length[i] = glm::length(dir);  // distance per unit of u
        RTCRayHit rh{};
        rh.ray.org_x = frame.origin.x;
        rh.ray.org_y = frame.origin.y;
        rh.ray.org_z = frame.origin.z;
        rh.ray.dir_x = static_cast<float>(dir.x);
        rh.ray.dir_y = static_cast<float>(dir.y);
        rh.ray.dir_z = static_cast<float>(dir.z);
        rh.ray.tnear = tnear;
        rh.ray.tfar = inf;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        b.face[i] = hit ? triangle_face[rh.hit.primID] : no_face;
        b.distance[i] = hit ? static_cast<float>(rh.ray.tfar * length[i]) : inf;
      }
      return;
    }
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) int valid[packet_size];
    RTCRayHit8 rh{};
    for (int i = 0; i < packet_size; ++i) {
      valid[i] = i < b.count ? -1 : 0;
      const dvec3 dir = i < b.count ? frame.direction(b.px[i], b.py[i]) : frame.u;
      length[i] = glm::length(dir);
      rh.ray.org_x[i] = frame.origin.x;
      rh.ray.org_y[i] = frame.origin.y;
      rh.ray.org_z[i] = frame.origin.z;
      rh.ray.dir_x[i] = static_cast<float>(dir.x);
      rh.ray.dir_y[i] = static_cast<float>(dir.y);
      rh.ray.dir_z[i] = static_cast<float>(dir.z);
      rh.ray.tnear[i] = tnear;
      rh.ray.tfar[i] = inf;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene, &context, &rh);
    for (int i = 0; i < b.count; ++i) {
      const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
      b.face[i] = hit ? triangle_face[rh.hit.primID[i]] : no_face;
      b.distance[i] = hit ? static_cast<float>(rh.ray.tfar[i] * length[i]) : inf;
    }
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

dvec3 default_anchor(const Environment& env) {
  bool any = false;
  dvec3 lo(0.0), hi(0.0);
  for (const Object& o : env.objects) {
    if (o.layer == Layer::terrain || o.face_count == 0) continue;
    lo = any ? glm::min(lo, o.bounds_min) : o.bounds_min;
    hi = any ? glm::max(hi, o.bounds_max) : o.bounds_max;
    any = true;
  }
  return any ? (lo + hi) * 0.5 : dvec3(0.0);
}

RayCaster::RayCaster(const Environment& env) : RayCaster(env, default_anchor(env)) {}

RayCaster::RayCaster(const Environment& env, const dvec3& anchor)
    : impl_(std::make_unique<Impl>()) {
  impl_->anchor = anchor;
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = new_face_geometry(impl_->device, env, anchor, impl_->triangle_face);
  for (const Face& face : env.faces) {
    impl_->face_normal.push_back(vec3(face.normal));
    impl_->plane_normal.push_back(face.normal);
    impl_->plane_offset.push_back(face.offset);
  }
  rtcSetGeometryUserData(geom, impl_.get());
  rtcSetGeometryIntersectFilterFunction(geom, Impl::reject_back_faces);
  commit_scene(impl_->device, impl_->scene, geom);
}

RayCaster::~RayCaster() = default;

dvec3 RayCaster::anchor() const { return impl_->anchor; }

Visibility RayCaster::cast(const Camera& camera, RayMode mode) const {
  Visibility out{FaceIdImage(camera.width, camera.height, no_face),
                 DepthImage(camera.width, camera.height, std::numeric_limits<float>::infinity())};
  const RayFrame frame(camera, impl_->anchor);
  const tbb::blocked_range2d<int> tiles(0, camera.height, tile_size, 0, camera.width, tile_size);
  tbb::parallel_for(
      tiles,
      [&](const tbb::blocked_range2d<int>& r) {
        // Packets of 4 elements × 2 lines, in the tile's order.
        for (int y0 = r.rows().begin(); y0 < r.rows().end(); y0 += 2) {
          for (int x0 = r.cols().begin(); x0 < r.cols().end(); x0 += 4) {
            Batch b;
            int xs[packet_size], ys[packet_size];
            for (int dy = 0; dy < 2; ++dy)
              for (int dx = 0; dx < 4; ++dx) {
                const int x = x0 + dx, y = y0 + dy;
                if (x >= r.cols().end() || y >= r.rows().end()) continue;
                xs[b.count] = x;
                ys[b.count] = y;
                b.px[b.count] = x + 0.5;
                b.py[b.count] = y + 0.5;
                ++b.count;
              }
            impl_->trace(frame, b, mode);
            for (int i = 0; i < b.count; ++i) {
              const std::size_t k = out.face.index(xs[i], ys[i]);
              out.face.pixels[k] = b.face[i];
              out.depth.pixels[k] = b.distance[i];
            }
          }
        }
      },
      tbb::simple_partitioner());  // fixed tiles, so packets hold the same rays for any thread
                                   // count
  return out;
}

std::span<const FaceShare> Coverage::at(int x, int y) const {
  const auto k =
      static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  return {shares.data() + offsets[k], shares.data() + offsets[k + 1]};
}

double Coverage::fraction(int x, int y, std::uint32_t face) const {
  for (const FaceShare& s : at(x, y))
    if (s.face == face) return static_cast<double>(s.samples) / samples_per_element;
  return 0.0;
}

Supersampled RayCaster::cast_supersampled(const Camera& camera, int n,
                                          const SampleTones* tones) const {
  if (n < 1) throw std::invalid_argument("supersampling needs at least 1×1 rays per element");
  const int w = camera.width, h = camera.height;
  const int samples = n * n;
  Supersampled out;
  out.majority = FaceIdImage(w, h, no_face);
  out.depth = DepthImage(w, h, std::numeric_limits<float>::infinity());
  if (tones) out.tone = ToneImage(w, h, tones->sky_tone);
  const double fog_k =
      tones && std::isfinite(tones->fog.half_distance) && tones->fog.half_distance > 0
          ? std::log(2.0) / tones->fog.half_distance
          : 0.0;
  const RayFrame frame(camera, impl_->anchor);
  // Shares per scan line, joined into one array once every line is done.
  std::vector<std::vector<FaceShare>> line_shares(static_cast<std::size_t>(h));
  std::vector<std::vector<std::uint32_t>> line_counts(static_cast<std::size_t>(h));
  tbb::parallel_for(0, h, [&](int y) {
    std::vector<unsigned> face(static_cast<std::size_t>(samples));
    std::vector<float> distance(static_cast<std::size_t>(samples));
    auto& shares = line_shares[static_cast<std::size_t>(y)];
    auto& counts = line_counts[static_cast<std::size_t>(y)];
    counts.reserve(static_cast<std::size_t>(w));
    for (int x = 0; x < w; ++x) {
      for (int s0 = 0; s0 < samples; s0 += packet_size) {
        Batch b;
        for (int s = s0; s < std::min(samples, s0 + packet_size); ++s, ++b.count) {
          b.px[b.count] = x + (s % n + 0.5) / n;
          b.py[b.count] = y + (s / n + 0.5) / n;
        }
        impl_->trace(frame, b, RayMode::packets);
        for (int i = 0; i < b.count; ++i) {
          face[static_cast<std::size_t>(s0 + i)] = b.face[i];
          distance[static_cast<std::size_t>(s0 + i)] = b.distance[i];
        }
      }
      if (tones) {
        double sum = 0.0;
        for (std::size_t s = 0; s < face.size(); ++s) {
          if (face[s] == no_face) {
            sum += tones->sky_tone;
            continue;
          }
          const double tone = tones->face_tones[face[s]];
          sum += tones->fog.tone + (tone - tones->fog.tone) * std::exp(-fog_k * distance[s]);
        }
        out.tone.at(x, y) = static_cast<float>(sum / samples);
      }
      std::vector<unsigned> sorted = face;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t first = shares.size();
      for (std::size_t i = 0; i < sorted.size();) {
        std::size_t j = i;
        while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
        shares.push_back({sorted[i], static_cast<std::uint32_t>(j - i)});
        i = j;
      }
      std::stable_sort(
          shares.begin() + static_cast<std::ptrdiff_t>(first), shares.end(),
          [](const FaceShare& a, const FaceShare& b) { return a.samples > b.samples; });
      const unsigned majority = shares[first].face;
      out.majority.at(x, y) = majority;
      if (majority != no_face) {
        // Distance along the centre ray to the majority face's plane, in double ENU.
        const dvec3 dir = frame.direction(x + 0.5, y + 0.5);
        const dvec3& normal = impl_->plane_normal[majority];
        const double along = glm::dot(normal, dir);
        const double u =
            along != 0.0
                ? (impl_->plane_offset[majority] - glm::dot(normal, camera.position)) / along
                : -1.0;
        if (u >= camera.near) {
          out.depth.at(x, y) = static_cast<float>(u * glm::length(dir));
        } else {
          double sum = 0.0;
          for (std::size_t s = 0; s < face.size(); ++s)
            if (face[s] == majority) sum += distance[s];
          out.depth.at(x, y) = static_cast<float>(sum / shares[first].samples);
        }
      }
      counts.push_back(static_cast<std::uint32_t>(shares.size() - first));
    }
  });
  Coverage& c = out.coverage;
  c.width = w;
  c.height = h;
  c.samples_per_element = samples;
  c.offsets.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) + 1);
  c.offsets.push_back(0);
  for (int y = 0; y < h; ++y) {
    for (std::uint32_t k : line_counts[static_cast<std::size_t>(y)])
      c.offsets.push_back(c.offsets.back() + k);
    c.shares.insert(c.shares.end(), line_shares[static_cast<std::size_t>(y)].begin(),
                    line_shares[static_cast<std::size_t>(y)].end());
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
