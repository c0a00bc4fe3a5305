#pragma once
/// The plain Embree primary-visibility peer: what a straightforward Embree program does
/// to answer "which face is seen through each element, and how far away", so that the
/// scan-line renderer's speed can be compared with Embree used plainly rather than with
/// the cross-check's caster (raycast.hpp), which pays for robustness and a back-face
/// filter.
///
/// - One thread: the device is created with `threads=1` (the scene build and the casts
///   run on the calling thread) and no TBB task is spawned.
/// - Default scene flags (RTC_SCENE_FLAG_NONE: not robust) and the default build quality.
/// - Each convex face is a triangle fan (v0, vk, vk+1), in one triangle geometry.
/// - Coherent packets of 16 rays (rtcIntersect16), one per 4×4 block of elements in
///   row-major block order; lanes of a block beyond the image are inactive.
/// - No intersection filter: a back face can be hit. For closed solids seen from
///   outside the nearest hit is a front face anyway; where the sensor is inside a solid
///   or under a surface this caster sees its back faces, the cross-check's does not.
///
/// The conventions are the cross-check caster's: vertices are float metres about
/// `default_anchor(env)` (ray origins formed in double as camera − anchor), the element
/// (x, y) is sampled through its centre (x + 0.5, y + 0.5) along the station point
/// direction (1, sx, sy), the ray's t runs along the boresight from the camera's near
/// distance, and the images hold the face index (`no_face`: nothing hit) and the
/// distance from the sensor in metres (infinity: nothing hit).
#include <memory>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

class PacketCaster {
 public:
  /// Builds the Embree scene of `env` (the faces are copied: `env` need not outlive it).
  /// Throws std::runtime_error if Embree fails.
  explicit PacketCaster(const Environment& env);
  ~PacketCaster();
  PacketCaster(const PacketCaster&) = delete;
  PacketCaster& operator=(const PacketCaster&) = delete;

  /// One ray per element centre of `camera`; `face` and `depth` are resized to the
  /// camera's width × height and overwritten. Not safe to call from several threads at
  /// once on one caster (the device is single-threaded).
  void cast(const Camera& camera, FaceIdImage& face, DepthImage& depth) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aeoss
