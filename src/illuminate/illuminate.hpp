#pragma once
/// Illumination (the seed's DATBAS): the tone of each face under one frame's conditions.
///
/// With L the unit vector toward the light, n the face's outward normal and s the
/// illumination strength, the light fraction is  a = s * (1 + L·n) / 2: 1 for a face
/// the full-strength light points straight at (bright tone), 0 for a face it points
/// straight away from (dark tone). Then
///     day   = day_dark   + (day_bright   − day_dark)   * a
///     night = night_dark + (night_bright − night_dark) * a
///     tone  = f * day + (1 − f) * night,    f = the day/night factor (1 full day).
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"

namespace aeoss {

/// The tone for one set of four tones and a unit normal.
float illuminated_tone(const FourTones& tones, const dvec3& normal, const Conditions& conditions);

/// One tone per face of `env`, indexed like `env.faces`.
std::vector<float> face_tones(const Environment& env, const Conditions& conditions);

}  // namespace aeoss
