#pragma once
/// Sensor attitude: the station point axes (columns u boresight, v right, w up, unit
/// ENU vectors; the seed's convention) from a look-at direction or from heading, pitch
/// and roll, back again, and their smooth interpolation.
///
/// Heading is the boresight's azimuth clockwise from north, pitch its elevation above
/// the horizon, roll a rotation about the boresight, positive right side down (the
/// image turns counter-clockwise on the display), all in degrees. The scan runs as on
/// the seed's display: lines from the top (+w) down, elements from the left (−v) right.
///
/// The axes (u, v, w) form a left-handed set (u × v = −w). Interpolation works on the
/// proper rotation R = [v u w] (which maps east, north, up to v, u, w) as a unit
/// quaternion, so that every interpolated frame is orthonormal by construction.
#include <glm/gtc/quaternion.hpp>

#include "core/frame_spec.hpp"

namespace aeoss {

using dquat = glm::dquat;

/// Axes looking along the unit vector `boresight`, level (no roll): v horizontal to the
/// right. Looking straight down or up, v points east.
dmat3 look_along(const dvec3& boresight);

/// Axes from heading, pitch and roll in degrees.
dmat3 axes_from_attitude(const Attitude& attitude);

/// Heading (0–360), pitch and roll of axes. At pitch ±90° heading is taken as 0 and
/// the rotation about the vertical goes into roll.
Attitude attitude_from_axes(const dmat3& axes);

dquat quaternion_from_axes(const dmat3& axes);
dmat3 axes_from_quaternion(const dquat& q);

/// Spherical linear interpolation from a to b by fraction f (the shorter way round).
dmat3 interpolate_axes(const dmat3& a, const dmat3& b, double f);

}  // namespace aeoss
