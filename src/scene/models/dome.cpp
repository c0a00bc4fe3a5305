/// Model book page `dome`: a hemispherical dome, optionally on a cylindrical drum.
///
///     size   = { diameter = 20.0, drum = 4.0 }  # metres; drum: wall under the dome, default 0
///     facets = 16          # faces around, 6..256 (default 16)
///     rings  = 6           # bands from the springing line to the crown, 2..64 (default 6)
///     tones.dome = { ... } # the dome (default 220/150/50/40)
///     tones.drum = { ... } # the drum wall and floor (default 150/100/150/140)
///
/// Vertex normals point away from the sphere's centre on the dome and radially on the
/// drum. facets * rings (+ facets for a drum) + 1 faces; one convex solid.
#include <cmath>

#include "scene/shapes.hpp"

namespace aeoss {

ModelPage dome_page() {
  return {"dome", "hemispherical dome on an optional drum", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double diameter = size.number("diameter", positive);
            const double drum = size.number_or("drum", 0.0, non_negative);
            size.finish();
            const int facets = static_cast<int>(object.integer_or("facets", 16, {6, 256}));
            const int rings = static_cast<int>(object.integer_or("rings", 6, {2, 64}));
            const FourTones dome = read_tone_group_or(object, "dome", {220, 150, 50, 40});
            const FourTones drum_tones = read_tone_group_or(object, "drum", {150, 100, 150, 140});
            finish_tones(object);
            const double r = diameter / 2;
            std::vector<ProfilePoint> profile;
            std::vector<FourTones> bands;
            if (drum > 0.0) {
              profile.push_back({r, 0.0, {1.0, 0.0}});
              bands.push_back(drum_tones);
            }
            for (int k = 0; k <= rings; ++k) {
              const double a = 0.5 * pi * k / rings;  // elevation from the springing line
              const double radius = k == rings ? 0.0 : r * std::cos(a);
              profile.push_back({radius, drum + r * std::sin(a), {std::cos(a), std::sin(a)}});
              if (k < rings) bands.push_back(dome);
            }
            add_revolution(out, place, dvec3(0.0), {0, 0, 1}, {1, 0, 0}, profile, facets, 0.0,
                           bands, drum_tones);
          }};
}

}  // namespace aeoss
