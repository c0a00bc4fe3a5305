#pragma once
/// The visibility cross-check: Embree 3 ray casting over the same compiled faces the
/// scan-line renderer draws, answering the same question through the same images:
/// which face is seen through each element, and how far away.
///
/// Scene. Built once per environment in the scene's local ENU frame, as float metres
/// relative to an *anchor* point (never ECEF, never raw ENU far from the content): the
/// anchor defaults to the centre of the bounds of the non-terrain objects, so a scene
/// whose buildings lie 5 000 km from its geodetic origin keeps float vertices of a few
/// hundred metres (an ulp of ~10⁻⁵ m) instead of 5·10⁶ m (an ulp of 0.5 m). Ray origins
/// are formed in double as camera − anchor before the cast to float, so precision holds
/// for any camera within tens of kilometres of the anchor (an ulp of ~2 mm at 30 km).
/// Each convex face becomes a triangle fan. The scene is built in robust mode
/// (RTC_SCENE_FLAG_ROBUST: watertight, no holes where rays pass through shared edges
/// and vertices) with high build quality.
///
/// Back faces are the program's business (Debian's Embree is built without back-face
/// culling): an intersection filter rejects hits on a face whose outward normal does
/// not point against the ray (dot(normal, direction) >= 0), as the view stage's culling
/// drops faces whose plane the sensor is not in front of.
///
/// Rays. The element (x, y) is sampled at (x + s, y + t) in pixel coordinates, with the
/// station point direction (1, sx, sy) of the projection in view.hpp; one ray per
/// element goes through its centre (s = t = 0.5), a supersampled cast of N×N rays per
/// element through the centres of an N×N grid of sub-elements. The ray's t runs along
/// the boresight (u), so tnear is the camera's near distance, as the view stage clips.
/// Rays go to Embree as coherent packets of 8 (4 elements × 2 lines) over tiles of at
/// most 16×16 shared among TBB's threads, or one by one (`RayMode::single`, the
/// reference path for the benchmark). The two paths' intersection tests round
/// differently, so a ray passing within rounding of an edge may take the other face of
/// it (a few elements in a sequence, always edge elements); and Embree's packet
/// traversal depends on which rays share a packet. The tiles are therefore cut the
/// same way whatever the threads (a simple partitioner down to a fixed grain), so each
/// mode gives the same images for any thread count.
///
/// Hits keep the nearest face; two faces at exactly the same distance (coplanar
/// layers) are decided by Embree's traversal, which is why the comparison resolves
/// coplanar layers by their stated priority (visibility_compare.hpp).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

struct Visibility {
  FaceIdImage face;
  DepthImage depth;  ///< distance from the sensor, metres; infinity where nothing is hit
};

/// One face seen by some of an element's sub-samples (`face` may be `no_face`: sky).
struct FaceShare {
  std::uint32_t face = no_face;
  std::uint32_t samples = 0;
};

/// Per element, the faces its N×N sub-samples see: an exact-in-the-limit coverage
/// fraction per face, the reference the accuracy studies compare anti-aliased
/// renderings with. Each element's shares are ordered by descending sample count, then
/// ascending face id, and their counts sum to `samples_per_element`.
struct Coverage {
  int width = 0;
  int height = 0;
  int samples_per_element = 1;         ///< N²
  std::vector<std::uint32_t> offsets;  ///< width·height + 1 offsets into `shares`
  std::vector<FaceShare> shares;

  [[nodiscard]] std::span<const FaceShare> at(int x, int y) const;
  /// Fraction (0–1) of the element's sub-samples that see `face`.
  [[nodiscard]] double fraction(int x, int y, std::uint32_t face) const;
};

/// What a sub-sample's tone is: the face's tone (DATBAS, 0–255) moved toward the fog
/// tone by exp(−ln 2 · distance / half_distance), as Frame 3 fogs its elements; the sky
/// tone where nothing is hit.
struct SampleTones {
  std::vector<float> face_tones;  ///< one per Environment face
  float sky_tone = 0.0f;
  Fog fog;  ///< half_distance infinity or <= 0: no fog
};

struct Supersampled {
  Coverage coverage;
  FaceIdImage majority;  ///< the face most sub-samples see (ties: the lower face id)
  /// The majority face's distance from the sensor at the element's centre, metres: where
  /// the centre ray meets the face's plane, as the scan-line renderer measures the depth
  /// of an element's most-covering face (infinity for sky; the mean distance of the
  /// face's sub-samples where the centre ray runs along the plane or meets it behind the
  /// near plane).
  DepthImage depth;
  ToneImage tone;  ///< the mean of the sub-samples' tones; empty without SampleTones
};

enum class RayMode : std::uint8_t {
  packets,  ///< coherent packets of 8 rays (rtcIntersect8)
  single,   ///< one ray at a time (rtcIntersect1)
};

/// The centre of the bounds of the environment's solids and decals (the terrain, often
/// far larger than the content, is left out); the origin when there are none.
dvec3 default_anchor(const Environment& env);

class RayCaster {
 public:
  /// The Embree scene of `env`, relative to `default_anchor(env)`.
  explicit RayCaster(const Environment& env);
  /// The Embree scene of `env`, relative to `anchor` (ENU metres).
  RayCaster(const Environment& env, const dvec3& anchor);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  [[nodiscard]] dvec3 anchor() const;

  /// One ray per element centre. Safe to call from several threads at once.
  [[nodiscard]] Visibility cast(const Camera& camera, RayMode mode = RayMode::packets) const;

  /// n×n rays per element (n >= 1): coverage, majority face and, given tones, the
  /// supersampled tone image. With n == 1 this is the centre ray's answer.
  [[nodiscard]] Supersampled cast_supersampled(const Camera& camera, int n,
                                               const SampleTones* tones = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Fraction of elements whose face ids agree (both `no_face` counts as agreement).
double face_agreement(const FaceIdImage& a, const FaceIdImage& b);

}  // namespace aeoss
