#include "flight/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace aeoss {

dmat3 look_along(const dvec3& boresight) {
  const dvec3 u = glm::normalize(boresight);
  dvec3 v = glm::cross(u, dvec3(0.0, 0.0, 1.0));
  if (glm::length(v) < 1e-9) v = dvec3(1.0, 0.0, 0.0);  // straight down or up: v east
  v = glm::normalize(v);
  return dmat3(u, v, glm::cross(v, u));
}

dmat3 axes_from_attitude(const Attitude& a) {
  const double h = a.heading * degrees, p = a.pitch * degrees, r = a.roll * degrees;
  const dvec3 u(std::cos(p) * std::sin(h), std::cos(p) * std::cos(h), std::sin(p));
  const dvec3 v0(std::cos(h), -std::sin(h), 0.0);  // level, to the right
  const dvec3 w0 = glm::cross(v0, u);
  const dvec3 v = std::cos(r) * v0 - std::sin(r) * w0;
  const dvec3 w = std::sin(r) * v0 + std::cos(r) * w0;
  return dmat3(u, v, w);
}

Attitude attitude_from_axes(const dmat3& axes) {
  const dvec3 u = axes[0], v = axes[1];
  Attitude a;
  a.pitch = std::asin(std::clamp(u.z, -1.0, 1.0)) / degrees;
  double h = 0.0;
  if (std::hypot(u.x, u.y) > 1e-12) h = std::atan2(u.x, u.y);
  a.heading = h / degrees;
  if (a.heading < 0.0) a.heading += 360.0;
  const dvec3 v0(std::cos(h), -std::sin(h), 0.0);
  const dvec3 w0 = glm::cross(v0, u);
  a.roll = std::atan2(-glm::dot(v, w0), glm::dot(v, v0)) / degrees;
  return a;
}

dquat quaternion_from_axes(const dmat3& axes) {
  return glm::normalize(glm::quat_cast(dmat3(axes[1], axes[0], axes[2])));
}

dmat3 axes_from_quaternion(const dquat& q) {
  const dmat3 r = glm::mat3_cast(glm::normalize(q));
  return dmat3(r[1], r[0], r[2]);
}

dmat3 interpolate_axes(const dmat3& a, const dmat3& b, double f) {
  const dquat qa = quaternion_from_axes(a);
  dquat qb = quaternion_from_axes(b);
  if (glm::dot(qa, qb) < 0.0) qb = -qb;  // the shorter way round
  return axes_from_quaternion(glm::slerp(qa, qb, f));
}

}  // namespace aeoss
