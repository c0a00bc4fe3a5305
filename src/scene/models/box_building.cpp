/// Model book page `box_building`: a flat-roofed rectangular building.
///
///     size  = { length = 40.0, width = 20.0, height = 8.0 }   # metres, all > 0
///     tones.roof  = { ... }    # the roof            (default 210/140/60/50)
///     tones.walls = { ... }    # the four walls and the unseen floor (default 150/100/150/140)
///
/// `length` runs along the object's heading. Six faces, one convex solid.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage box_building_page() {
  return {"box_building", "flat-roofed rectangular building", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double length = size.number("length", positive);
            const double width = size.number("width", positive);
            const double height = size.number("height", positive);
            size.finish();
            const FourTones roof = read_tone_group_or(object, "roof", {210, 140, 60, 50});
            const FourTones walls = read_tone_group_or(object, "walls", {150, 100, 150, 140});
            finish_tones(object);
            add_box(out, place, length, width, 0.0, height, roof, walls);
          }};
}

}  // namespace aeoss
