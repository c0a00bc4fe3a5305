#pragma once
/// Math aliases over GLM. Geometry is double in the scene's local east-north-up frame
/// (metres); renderers receive float relative to the camera or the origin.
#include <glm/glm.hpp>
#include <vector>

namespace aeoss {

using dvec2 = glm::dvec2;
using dvec3 = glm::dvec3;
using dmat3 = glm::dmat3;
using vec2 = glm::vec2;
using vec3 = glm::vec3;

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double degrees = pi / 180.0;  ///< multiply degrees by this to get radians

/// Sutherland–Hodgman: the part of the convex polygon `in` (2D or 3D corners) where
/// f(p) >= 0, f linear, into `out` (cleared first; not `in`). Corners kept are copied
/// exactly.
template <class V, class F>
void clip_half_space(const std::vector<V>& in, F f, std::vector<V>& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const V& a = in[i];
    const V& b = in[(i + 1) % in.size()];
    const double fa = f(a), fb = f(b);
    if (fa >= 0.0) out.push_back(a);
    if ((fa >= 0.0) != (fb >= 0.0)) out.push_back(a + (b - a) * (fa / (fa - fb)));
  }
}
template <class V, class F>
std::vector<V> clip_half_space(const std::vector<V>& in, F f) {
  std::vector<V> out;
  clip_half_space(in, f, out);
  return out;
}

}  // namespace aeoss
