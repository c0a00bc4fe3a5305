/// Model book page `gable_roof_building`: a rectangular building under a pitched roof
/// whose ridge runs along the length.
///
///     size = { length = 14.0, width = 10.0, eave = 3.0, ridge = 6.0 }  # metres; ridge > eave
///     tones.roof  = { ... }   # the two roof planes (default 230/160/40/35)
///     tones.walls = { ... }   # walls, gable ends and floor (default 150/100/150/140)
///
/// `eave` is the wall height, `ridge` the height of the ridge line. Seven faces, one
/// convex solid.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage gable_roof_building_page() {
  return {"gable_roof_building", "building with a gable (pitched) roof", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const RoofedSize s = read_roofed_size(object);
            const FourTones roof = read_tone_group_or(object, "roof", {230, 160, 40, 35});
            const FourTones walls = read_tone_group_or(object, "walls", {150, 100, 150, 140});
            finish_tones(object);
            add_gable_building(out, place, s.length, s.width, s.eave, s.ridge, roof, walls);
          }};
}

}  // namespace aeoss
