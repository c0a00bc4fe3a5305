/// Model book page `road`: a road surface along a polyline, following the terrain.
///
///     points = [0.0, 0.0,  120.0, 0.0,  200.0, 60.0]   # x, y pairs, local metres (>= 2 points,
///                          # each within ±1e7); with heading = 90 they are metres east
///                          # and north of `at`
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
/// part of their own (`name#2`, ...), so that each part lies on few terrain tiles; at most
/// `max_road_pieces` (100 000) pieces.
#include <cmath>

#include "scene/shapes.hpp"

namespace aeoss {

ModelPage road_page() {
  return {"road", "road surface along a polyline, following the terrain (decal layer)",
          Layer::decal, [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const std::vector<double> xy = object.number_array("points", object_reach);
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
            if (const std::string why = add_road_strip(out, place, p, width, lift, step, surface);
                !why.empty())
              object.fail("points", why);
          }};
}

}  // namespace aeoss
