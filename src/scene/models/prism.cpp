/// Model book page `prism`: a custom structure given as an outline on the ground
/// extruded upward (a building of any plan, a wall, a berm's section turned flat).
///
///     outline = [0.0, 0.0,  30.0, 0.0,  30.0, 10.0,  10.0, 10.0,  10.0, 30.0,  0.0, 30.0]
///                          # x, y pairs, local metres, a simple polygon of either winding
///     height  = 6.0        # metres > 0
///     base    = 0.0        # metres above the placement height (default 0)
///     tones.top   = { ... }  # (default 210/140/60/50)
///     tones.sides = { ... }  # sides and bottom (default 150/100/150/140)
///
/// A non-convex outline is split into convex pieces (ear clipping, then Hertel–Mehlhorn
/// merging), each its own part, and the split is reported. The pieces have walls only on
/// the outline: where two meet, no one sees a wall. (Such walls once showed in the
/// anti-aliased edge elements of the nearer piece: on `valley-town-low-pass`, every 40th
/// frame against 4×4 rays per element, tone RMSE 0.637 with them and 0.583 without. Since
/// the scan gives each sample to the nearer of two faces that change places inside an
/// element, 0.401 both.) A self-intersecting outline is an error.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage prism_page() {
  return {"prism", "custom outline extruded upward (non-convex outlines are split)", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const std::vector<double> xy = object.number_array("outline");
            if (xy.size() < 6 || xy.size() % 2 != 0)
              object.fail("outline", "needs x, y pairs of at least three corners");
            const double height = object.number("height", positive);
            const double base = object.number_or("base", 0.0);
            const FourTones top = read_tone_group_or(object, "top", {210, 140, 60, 50});
            const FourTones sides = read_tone_group_or(object, "sides", {150, 100, 150, 140});
            finish_tones(object);
            std::vector<dvec2> outline;
            for (std::size_t i = 0; i < xy.size(); i += 2) outline.emplace_back(xy[i], xy[i + 1]);
            for (std::size_t i = 0; i < outline.size(); ++i)
              if (glm::length(outline[i] - outline[(i + 1) % outline.size()]) < 1e-9)
                object.fail("outline",
                            "corner " + std::to_string(i + 1) + " repeats the next corner");
            if (std::abs(twice_signed_area(outline)) < 1e-9)
              object.fail("outline", "the outline has no area");
            const auto pieces = convex_pieces(outline);
            if (pieces.empty()) object.fail("outline", "the outline crosses itself");
            if (pieces.size() > 1)
              out.note("non-convex outline split into " + std::to_string(pieces.size()) +
                       " convex parts");
            add_split_prism(out, place, {outline}, pieces, base, base + height, top, sides);
          }};
}

}  // namespace aeoss
