#pragma once
/// Illumination (the seed's DATBAS): the tones of the faces, and of the corners of
/// curved faces, under one frame's conditions.
///
/// With L the unit vector toward the light, n a unit normal (the face's, or a corner's
/// vertex normal) and s the illumination strength, the light fraction is
/// a = s · (1 + L·n) / 2: 1 where the full-strength light points straight at the
/// surface (bright tone), 0 where it points straight away (dark tone). Then
///     day   = day_dark   + (day_bright   − day_dark)   · a
///     night = night_dark + (night_bright − night_dark) · a
///     tone  = f · day + (1 − f) · night,    f = the day/night factor (1 full day).
///
/// As in the seed, illumination is computed only when the illumination conditions
/// change: `ToneCache` keeps the last result and recomputes only for different
/// (day/night, direction, strength). Fog is not part of illumination.
#include <memory>
#include <mutex>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"

namespace aeoss {

/// The tones of one frame: one per face, and for faces with vertex normals one per
/// corner (`corner_first[f]` indexes `corner` for face f; -1 for flat faces).
struct SceneTones {
  std::vector<float> face;
  std::vector<int> corner_first;
  std::vector<float> corner;
};

/// The tone for one set of four tones and a unit normal.
float illuminated_tone(const FourTones& tones, const dvec3& normal, const Conditions& conditions);

/// One tone per face of `env`, indexed like `env.faces`.
std::vector<float> face_tones(const Environment& env, const Conditions& conditions);

/// Face and corner tones of `env` (corner tones only when `curvature` is set).
SceneTones scene_tones(const Environment& env, const Conditions& conditions, bool curvature = true);

/// Keeps the tones of the last illumination conditions asked for; thread-safe.
class ToneCache {
 public:
  explicit ToneCache(const Environment& env) : env_(env) {}
  /// The tones under these conditions, computed only if they differ from the last.
  std::shared_ptr<const SceneTones> get(const Conditions& conditions, bool curvature);
  /// How many times the tones were computed (for tests and reports).
  [[nodiscard]] int computed() const { return computed_; }

 private:
  const Environment& env_;
  std::mutex mutex_;
  std::shared_ptr<const SceneTones> last_;
  Conditions last_conditions_;
  bool last_curvature_ = false;
  int computed_ = 0;
};

}  // namespace aeoss
