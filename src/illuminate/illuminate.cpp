#include "illuminate/illuminate.hpp"

namespace aeoss {

float illuminated_tone(const FourTones& t, const dvec3& normal, const Conditions& c) {
  const double a = c.illumination_strength * (1.0 + glm::dot(c.illumination, normal)) / 2.0;
  const double day = t.day_dark + (t.day_bright - t.day_dark) * a;
  const double night = t.night_dark + (t.night_bright - t.night_dark) * a;
  return static_cast<float>(c.day_night * day + (1.0 - c.day_night) * night);
}

std::vector<float> face_tones(const Environment& env, const Conditions& conditions) {
  std::vector<float> tones(env.faces.size());
  for (std::size_t i = 0; i < env.faces.size(); ++i)
    tones[i] = illuminated_tone(env.faces[i].tones, env.faces[i].normal, conditions);
  return tones;
}

SceneTones scene_tones(const Environment& env, const Conditions& conditions, bool curvature) {
  SceneTones out;
  out.face = face_tones(env, conditions);
  out.corner_first.assign(env.faces.size(), -1);
  if (!curvature) return out;
  for (std::size_t f = 0; f < env.faces.size(); ++f) {
    const Face& face = env.faces[f];
    if (face.vertex_normals.empty()) continue;
    out.corner_first[f] = static_cast<int>(out.corner.size());
    for (const dvec3& n : face.vertex_normals)
      out.corner.push_back(illuminated_tone(face.tones, n, conditions));
  }
  return out;
}

namespace {
bool same_illumination(const Conditions& a, const Conditions& b) {
  return a.day_night == b.day_night && a.illumination == b.illumination &&
         a.illumination_strength == b.illumination_strength;
}
}  // namespace

std::shared_ptr<const SceneTones> ToneCache::get(const Conditions& conditions, bool curvature) {
  const std::lock_guard lock(mutex_);
  if (!last_ || last_curvature_ != curvature || !same_illumination(last_conditions_, conditions)) {
    last_ = std::make_shared<const SceneTones>(scene_tones(env_, conditions, curvature));
    last_conditions_ = conditions;
    last_curvature_ = curvature;
    ++computed_;
  }
  return last_;
}

}  // namespace aeoss
