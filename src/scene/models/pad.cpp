/// Model book page `pad`: a concrete pad or apron, a thin slab on the ground.
///
///     size  = { length = 60.0, width = 30.0, thickness = 0.2 }  # metres; thickness optional
///     tones.surface = { ... }   # top and edges
///
/// Pads are decals: they lie on the terrain and take priority over it, and under
/// solids. Six faces.
#include "scene/models/box.hpp"

namespace aeoss {

ModelPage pad_page() {
  return {"pad", "thin slab on the ground (decal layer)", Layer::decal,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double length = size.number("length", positive);
            const double width = size.number("width", positive);
            const double thickness = size.number_or("thickness", 0.2, positive);
            size.finish();
            const FourTones surface = read_tone_group(object, "surface");
            object.table("tones").finish();
            add_box(out, place, length, width, 0.0, thickness, surface, surface);
          }};
}

}  // namespace aeoss
