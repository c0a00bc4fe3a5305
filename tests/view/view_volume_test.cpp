// Boxes against the view volume (box_test): +1 exactly where box_outside holds, and −1
// only where every point of the box passes every clip test, so that the faces of a
// cluster found inside may be projected without one. Cameras of many poses, fields and
// near distances, at the origin and 2 000 km from it; boxes inside, outside, across a
// plane, and with a corner a hair inside a plane.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "view/view.hpp"

using namespace aeoss;

namespace {

Camera camera_at(const dvec3& position, double heading, double pitch, double roll,
                 double half_h_degrees, double near) {
  const double ch = std::cos(heading), sh = std::sin(heading), cp = std::cos(pitch),
               sp = std::sin(pitch);
  const dvec3 u(sh * cp, ch * cp, sp);
  const dvec3 level_right = glm::normalize(glm::cross(u, dvec3(0.0, 0.0, 1.0)));
  const dvec3 level_up = glm::cross(level_right, u);
  const dvec3 v = std::cos(roll) * level_right - std::sin(roll) * level_up;
  Camera c;
  c.position = position;
  c.axes = dmat3(u, v, glm::cross(v, u));
  c.tan_half_h = std::tan(half_h_degrees * 3.14159265358979 / 180.0);
  c.width = 640;
  c.height = 480;
  c.tan_half_v = c.tan_half_h * 0.75;
  c.near = near;
  return c;
}

/// The five clip tests of a point, as Frame 2 makes them (kept where >= 0).
bool kept_by_every_plane(const Camera& c, const dvec3& enu) {
  const dvec3 p = to_station(c, enu);
  return p.x - c.near >= 0.0 && p.x * c.tan_half_h - p.y >= 0.0 &&
         p.x * c.tan_half_h + p.y >= 0.0 && p.x * c.tan_half_v - p.z >= 0.0 &&
         p.x * c.tan_half_v + p.z >= 0.0;
}

}  // namespace

TEST_CASE("box_test: outside exactly as box_outside, inside only where every point is kept",
          "[view]") {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0, outside = 0, across = 0, points = 0;
  for (const double origin : {0.0, 2.0e6}) {
    for (int k = 0; k < 400; ++k) {
      const dvec3 position(origin + 1000.0 * unit(rng), -origin + 1000.0 * unit(rng),
                           50.0 + 500.0 * unit(rng));
      const Camera c =
          camera_at(position, 6.28 * unit(rng), -1.2 * unit(rng) + 0.3, 0.6 * (unit(rng) - 0.5),
                    5.0 + 40.0 * unit(rng), k % 3 == 0 ? 1e-3 : 0.5 + 5.0 * unit(rng));
      for (int b = 0; b < 20; ++b) {
        // A box about a point along a ray of the field (or beyond it), of a size from
        // centimetres to kilometres.
        const double range = std::pow(10.0, 4.0 * unit(rng) - 1.0);
        const double sx = (2.6 * unit(rng) - 1.3) * c.tan_half_h,
                     sy = (2.6 * unit(rng) - 1.3) * c.tan_half_v;
        const dvec3 centre = c.position + range * (c.axes[0] + sx * c.axes[1] + sy * c.axes[2]);
        const dvec3 half = range * dvec3(unit(rng), unit(rng), unit(rng)) * 0.3;
        const dvec3 lo = centre - half, hi = centre + half;
        const int side = box_test(c, lo, hi);
        CHECK((side > 0) == box_outside(c, lo, hi));
        if (side > 0) ++outside;
        if (side == 0) ++across;
        if (side >= 0) continue;
        ++inside;
        // Every corner, and points on every face and inside, pass every clip test.
        for (int i = 0; i < 8; ++i) {
          const dvec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
          CHECK(kept_by_every_plane(c, corner));
        }
        for (int i = 0; i < 40; ++i) {
          dvec3 t(unit(rng), unit(rng), unit(rng));
          t[i % 3] = (i / 3) % 2 == 0 ? 0.0 : t[i % 3];  // a face's point, or within
          const dvec3 p = lo + t * (hi - lo);
          CHECK(kept_by_every_plane(c, p));
          ++points;
        }
      }
    }
  }
  // Each answer is given often: the checks above are not vacuous.
  CHECK(inside > 1000);
  CHECK(outside > 1000);
  CHECK(across > 1000);
  CHECK(points > 40000);
}

TEST_CASE("box_test: a box with a corner a hair inside a plane is not inside", "[view]") {
  // Looking east along +x, level: the near plane is x = position.x + near, and the
  // right-hand plane is y = position.y - (x - position.x)·tan_half_h.
  for (const double origin : {0.0, 2.0e6}) {
    const Camera c =
        camera_at(dvec3(origin, 0.0, 100.0), 3.14159265358979 / 2, 0.0, 0.0, 20.0, 1.0);
    const double near_x = c.position.x + c.near;
    // Its west face on (or just east of) the near plane, the rest well inside: within
    // the margin (3e-9 m here: the corners' station coordinates sum to about 1.1 m), it
    // is not inside; beyond it, it is.
    for (const double gap : {0.0, 1e-12, 1e-10, 1e-9, 1e-6}) {
      const dvec3 lo(near_x + gap, c.position.y - 0.01, c.position.z - 0.01);
      const dvec3 hi(near_x + 0.1, c.position.y + 0.01, c.position.z + 0.01);
      CHECK(box_test(c, lo, hi) == (gap > 1e-7 ? -1 : 0));
    }
    // Moved a metre in, it is inside.
    const dvec3 lo(near_x + 1.0, c.position.y - 0.01, c.position.z - 0.01);
    const dvec3 hi(near_x + 1.1, c.position.y + 0.01, c.position.z + 0.01);
    CHECK(box_test(c, lo, hi) == -1);
    // Wholly west of the near plane, by any amount, it is outside.
    CHECK(box_test(c, lo - dvec3(1.1 + 1e-9, 0.0, 0.0), hi - dvec3(1.1 + 1e-9, 0.0, 0.0)) == 1);
  }
}
