#pragma once
/// The visibility cross-check: Embree 3 ray casting over the same compiled faces the
/// scan-line renderer draws, one ray through each element centre, answering the same
/// question through the same images: which face is seen, and how far away.
///
/// The Embree scene is built once per environment in the scene's local ENU frame
/// (float, metres about the origin; never ECEF). Each convex face becomes a triangle
/// fan. Back faces are the program's business (Debian's Embree is built without
/// back-face culling): an intersection filter rejects hits on a face whose outward
/// normal points away from the ray's origin, as the view stage's culling does.
#include <memory>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

struct Visibility {
  FaceIdImage face;
  DepthImage depth;  ///< distance from the sensor, metres; infinity where nothing is hit
};

class RayCaster {
 public:
  explicit RayCaster(const Environment& env);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// One ray per element centre. Safe to call from several threads at once.
  [[nodiscard]] Visibility cast(const Camera& camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Fraction of elements whose face ids agree (both `no_face` counts as agreement).
double face_agreement(const FaceIdImage& a, const FaceIdImage& b);

}  // namespace aeoss
