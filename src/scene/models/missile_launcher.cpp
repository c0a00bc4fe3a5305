/// Model book page `missile_launcher`: a missile on its launcher — a base, an inclined
/// rail and the missile lying on it.
///
///     size      = { length = 12.0, diameter = 1.0 }  # the missile, metres > 0
///     elevation = 30.0     # rail angle above horizontal, degrees 0..80 (default 30)
///     facets    = 12       # faces around the missile's body, 6..64 (default 12)
///     tones.missile  = { ... }  # (default 230/170/70/60)
///     tones.launcher = { ... }  # base and rail (default 140/100/120/110)
///
/// The rail rises along the heading from the back of the base. The base is
/// 0.6 length by 2.5 diameters, max(0.8, diameter) high; the rail 0.8 length long. The
/// missile (a cylindrical body of 0.8 length and a conical nose) lies 2 cm above the
/// rail; its surface carries vertex normals. Three convex parts.
#include <cmath>

#include "scene/shapes.hpp"

namespace aeoss {

ModelPage missile_launcher_page() {
  return {"missile_launcher", "missile on an inclined launcher rail", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double length = size.number("length", positive);
            const double diameter = size.number("diameter", positive);
            size.finish();
            const double elevation = object.number_or("elevation", 30.0, {0.0, 80.0}) * degrees;
            const int facets = static_cast<int>(object.integer_or("facets", 12, {6, 64}));
            const FourTones missile = read_tone_group_or(object, "missile", {230, 170, 70, 60});
            const FourTones launcher = read_tone_group_or(object, "launcher", {140, 100, 120, 110});
            finish_tones(object);
            const double base_height = std::max(0.8, diameter);
            add_block(out, place, {-0.3 * length, -1.25 * diameter, 0.0},
                      {0.3 * length, 1.25 * diameter, base_height}, launcher, launcher);
            out.begin_part();
            // The rail in the x-z plane: along a, thickness along n, about its pivot on the
            // base's top back edge; every point is at or above the base's top.
            const dvec2 a(std::cos(elevation), std::sin(elevation)), n(-a.y, a.x);
            const dvec2 pivot(-0.3 * length, base_height);
            const double rail = 0.8 * length, thick = 0.3 * diameter;
            const std::vector<dvec2> beam{pivot, pivot + rail * a, pivot + rail * a + thick * n,
                                          pivot + thick * n};
            add_extrusion(out, place, dvec3(0.0), {1, 0, 0}, {0, 0, 1}, beam, -0.4 * diameter,
                          0.4 * diameter, launcher, launcher);
            out.begin_part();
            const double r = diameter / 2;
            const double inradius = r * std::cos(pi / facets);
            const dvec2 start = pivot + 0.1 * length * a + (thick + 0.02 + inradius) * n;
            const dvec3 axis(a.x, 0.0, a.y), down(-n.x, 0.0, -n.y);
            const double nose = 0.2 * length;
            // The body is smooth round its axis; the nose meets it at a crease (zero normals).
            std::vector<ProfilePoint> profile{
                {r, 0.0, {1, 0}}, {r, length - nose, {0, 0}}, {0.0, length, {0, 0}}};
            // phase -pi/facets centres a facet on `down`, so the body's flat underside faces the
            // rail.
            add_revolution(out, place, dvec3(start.x, 0.0, start.y), axis, down, profile, facets,
                           -pi / facets, {missile, missile}, missile);
          }};
}

}  // namespace aeoss
