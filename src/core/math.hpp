#pragma once
/// Math aliases over GLM. Geometry is double in the scene's local east-north-up frame
/// (metres); renderers receive float relative to the camera or the origin.
#include <glm/glm.hpp>

namespace aeoss {

using dvec2 = glm::dvec2;
using dvec3 = glm::dvec3;
using dmat3 = glm::dmat3;
using vec2 = glm::vec2;
using vec3 = glm::vec3;

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double degrees = pi / 180.0;  ///< multiply degrees by this to get radians

}  // namespace aeoss
