/// Model book page `pad`: a concrete pad or apron, a thin level slab on the ground.
///
///     size  = { length = 60.0, width = 30.0, thickness = 0.2 }  # metres; thickness optional
///     tones.surface = { ... }   # top and edges (default 200/170/95/90)
///
/// Pads are decals: they lie on the terrain and take priority over it, and under
/// solids. The slab's top is `thickness` above the ground at `at` (its lift above the
/// terrain surface, 0.2 m by default), so ray casting never meets two coplanar
/// surfaces. Place pads on level ground. Six faces.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage pad_page() {
  return {"pad", "thin slab on the ground (decal layer)", Layer::decal,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double length = size.number("length", positive);
            const double width = size.number("width", positive);
            const double thickness = size.number_or("thickness", 0.2, {0.01, 5.0});
            size.finish();
            const FourTones surface = read_tone_group_or(object, "surface", {200, 170, 95, 90});
            finish_tones(object);
            add_box(out, place, length, width, 0.0, thickness, surface, surface);
          }};
}

}  // namespace aeoss
