/// Model book page `road`: a road surface along a polyline, following the terrain.
///
///     points = [0.0, 0.0,  120.0, 0.0,  200.0, 60.0]   # x, y pairs, local metres (>= 2 points);
///                          # with heading = 90 they are metres east and north of `at`
///     width  = 8.0         # metres (default 8)
///     lift   = 0.1         # metres above the terrain surface, 0.02..1 (default 0.1)
///     step   = 10.0        # longest piece along the road on a terrain grid, metres (default 10)
///     tones.surface = { ... }  # (default 90/75/110/105)
///
/// A decal: a one-sided sheet seen from above (not a closed solid), drawn over the
/// terrain and under solids. Its corners sit `lift` above the terrain (bilinear
/// heights), so ray casting never meets it coplanar with the ground; keep the terrain's
/// merge tolerance below the lift. Bends are mitred. On a terrain grid each piece
/// whose corners are not coplanar becomes two triangles, and every eight pieces make a
/// part of their own (`name#2`, ...), so that each part lies on few terrain tiles.
#include <cmath>

#include "scene/shapes.hpp"

namespace aeoss {

ModelPage road_page() {
  return {"road", "road surface along a polyline, following the terrain (decal layer)",
          Layer::decal, [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const std::vector<double> xy = object.number_array("points");
            if (xy.size() < 4 || xy.size() % 2 != 0)
              object.fail("points", "needs x, y pairs of at least two points");
            const double width = object.number_or("width", 8.0, positive);
            const double lift = object.number_or("lift", 0.1, {0.02, 1.0});
            const double step = object.number_or("step", 10.0, {0.5, 1e6});
            const FourTones surface = read_tone_group_or(object, "surface", {90, 75, 110, 105});
            finish_tones(object);
            std::vector<dvec2> p;
            for (std::size_t i = 0; i < xy.size(); i += 2) p.emplace_back(xy[i], xy[i + 1]);
            for (std::size_t i = 0; i + 1 < p.size(); ++i)
              if (glm::length(p[i + 1] - p[i]) < 1e-6)
                object.fail("points", "two consecutive points coincide");
            // Left offsets at every point: mitred at bends, at most twice the half width.
            std::vector<dvec2> left(p.size());
            for (std::size_t i = 0; i < p.size(); ++i) {
              const dvec2 in = glm::normalize(p[std::max<std::size_t>(i, 1)] -
                                              p[std::max<std::size_t>(i, 1) - 1]);
              const dvec2 on = glm::normalize(p[std::min(i + 1, p.size() - 1)] -
                                              p[std::min(i + 1, p.size() - 1) - 1]);
              const dvec2 nin(-in.y, in.x), non(-on.y, on.x);
              dvec2 m = glm::normalize(nin + non);
              const double c = glm::dot(m, non);
              if (c < 0.5) object.fail("points", "a bend is sharper than 120 degrees");
              left[i] = m * (width / 2 / c);
            }
            const bool grid = place.terrain && !place.terrain->empty();
            auto corner = [&](const dvec2& q) {
              dvec3 e = place.to_enu({q.x, q.y, 0.0});
              e.z = place.ground(e) + lift;
              return e;
            };
            // On a terrain grid the road is cut into parts of a few pieces each, so that
            // each part lies on a few terrain tiles and is ordered among them.
            constexpr int pieces_per_part = 8;
            int in_part = 0;
            for (std::size_t i = 0; i + 1 < p.size(); ++i) {
              const double length = glm::length(p[i + 1] - p[i]);
              const int pieces = grid ? std::max(1, static_cast<int>(std::ceil(length / step))) : 1;
              for (int k = 0; k < pieces; ++k) {
                if (grid && in_part++ == pieces_per_part) out.begin_part(), in_part = 1;
                const double t0 = static_cast<double>(k) / pieces,
                             t1 = static_cast<double>(k + 1) / pieces;
                auto at = [&](double t, double side) {
                  const dvec2 centre = p[i] + t * (p[i + 1] - p[i]);
                  const dvec2 off = (1 - t) * left[i] + t * left[i + 1];
                  return corner(centre + side * off);
                };
                const dvec3 r0 = at(t0, -1), r1 = at(t1, -1), l1 = at(t1, 1), l0 = at(t0, 1);
                const dvec3 n = glm::cross(r1 - r0, l0 - r0);
                if (std::abs(glm::dot(glm::normalize(n), l1 - r0)) < 1e-7) {
                  out.add_face({r0, r1, l1, l0}, surface);
                } else {
                  out.add_face({r0, r1, l1}, surface);
                  out.add_face({r0, l1, l0}, surface);
                }
              }
            }
          }};
}

}  // namespace aeoss
