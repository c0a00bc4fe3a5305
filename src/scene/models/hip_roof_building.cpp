/// Model book page `hip_roof_building`: a rectangular building under a hip roof (all
/// four roof planes slope down to the eaves).
///
///     size = { length = 40.0, width = 20.0, eave = 6.0, ridge = 10.0 }  # metres; ridge > eave
///     ridge_length = 20.0     # metres, 0 <= ridge_length < length; default length - width
///     tones.roof  = { ... }   # the four roof planes (default 230/160/40/35)
///     tones.walls = { ... }   # four walls and floor (default 150/100/150/140)
///
/// Nine faces (two trapezoids and two triangles over five wall and floor faces), one
/// convex solid; with ridge_length = 0 the roof is a pyramid.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage hip_roof_building_page() {
  return {
      "hip_roof_building", "building with a hip roof", Layer::solid,
      [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
        const RoofedSize s = read_roofed_size(object);
        const double ridge_length =
            object.number_or("ridge_length", std::max(s.length - s.width, 0.0), {0.0, s.length});
        if (ridge_length >= s.length) object.fail("ridge_length", "must be shorter than length");
        const FourTones roof = read_tone_group_or(object, "roof", {230, 160, 40, 35});
        const FourTones walls = read_tone_group_or(object, "walls", {150, 100, 150, 140});
        finish_tones(object);
        add_hip_building(out, place, s.length, s.width, s.eave, s.ridge, ridge_length, roof, walls);
      }};
}

}  // namespace aeoss
