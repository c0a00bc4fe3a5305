/// Model book page `tank`: a vertical cylindrical storage tank with a flat roof.
///
///     size   = { diameter = 30.0, height = 14.0 }   # metres, > 0
///     facets = 24          # flat wall faces around, 6..256 (default 24)
///     fill   = 0.6         # liquid level as a fraction of the height, 0..1 (default 0: empty)
///     tones.roof   = { ... }  # roof and floor (default 210/150/60/50)
///     tones.wall   = { ... }  # wall above the liquid line (default 160/110/100/90)
///     tones.liquid = { ... }  # wall below the liquid line (default: the seed's FLIR look,
///                             #  cooler by day and warmer by night: 120/90/150/130)
///
/// The wall faces carry vertex normals (the seed's curvature simulation): the same
/// facets, shaded as a smooth cylinder. facets + 2 faces, or 2 * facets + 2 when
/// 0 < fill < 1. One convex solid.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage tank_page() {
  return {"tank", "cylindrical storage tank with a fill level", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double diameter = size.number("diameter", positive);
            const double height = size.number("height", positive);
            size.finish();
            const int facets = static_cast<int>(object.integer_or("facets", 24, {6, 256}));
            const double fill = object.number_or("fill", 0.0, {0.0, 1.0});
            const FourTones roof = read_tone_group_or(object, "roof", {210, 150, 60, 50});
            const FourTones wall = read_tone_group_or(object, "wall", {160, 110, 100, 90});
            const FourTones liquid = read_tone_group_or(object, "liquid", {120, 90, 150, 130});
            finish_tones(object);
            const double r = diameter / 2;
            const dvec2 radial(1.0, 0.0);
            std::vector<ProfilePoint> profile{{r, 0.0, radial}};
            std::vector<FourTones> bands;
            if (fill > 0.0 && fill < 1.0) {
              profile.push_back({r, fill * height, radial});
              bands.push_back(liquid);
            }
            profile.push_back({r, height, radial});
            bands.push_back(fill >= 1.0 ? liquid : wall);
            add_revolution(out, place, dvec3(0.0), {0, 0, 1}, {1, 0, 0}, profile, facets, 0.0,
                           bands, roof);
          }};
}

}  // namespace aeoss
