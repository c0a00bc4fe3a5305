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

}  // namespace aeoss
