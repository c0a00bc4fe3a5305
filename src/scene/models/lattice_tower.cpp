/// Model book page `lattice_tower`: a square lattice tower or scaffolding of thin
/// members — the fine detail that should only appear as the sensor closes in.
///
///     size   = { width = 6.0, height = 30.0 }  # metres > 0, outside the legs
///     levels = 6           # panels up each side, 1..50 (default 6)
///     member = 0.3         # member cross-section, metres (default 0.3; < width / 4)
///     tones.members = { ... }  # (default 180/120/90/80)
///
/// Four corner legs, a ring of horizontal members at each of the levels + 1 heights and
/// one diagonal brace per panel (alternating), all as thin convex boxes that touch but
/// never interpenetrate, so every pair is separable. 4 legs + 4 (levels + 1)
/// horizontals + 4 levels braces, six faces each.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage lattice_tower_page() {
  return {"lattice_tower", "square lattice tower / scaffolding of thin members", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double width = size.number("width", positive);
            const double height = size.number("height", positive);
            size.finish();
            const int levels = static_cast<int>(object.integer_or("levels", 6, {1, 50}));
            const double m = object.number_or("member", 0.3, positive);
            if (m >= width / 4) object.fail("member", "must be less than a quarter of the width");
            if (m * (levels + 1) >= height) object.fail("member", "too thick for this many levels");
            const FourTones tones = read_tone_group_or(object, "members", {180, 120, 90, 80});
            finish_tones(object);
            const double w = width / 2;
            const double pitch = (height - m) / levels;
            for (int side = 0; side < 4; ++side) {
              // Each side is built in the frame turned by 90 degrees per side: its members lie in
              // the band y in [-w, -w + m]; its leg is at the (-w, -w) corner.
              Placement turned = place;
              turned.heading += 90.0 * side;
              add_block(out, turned, {-w, -w, 0.0}, {-w + m, -w + m, height}, tones, tones);
              out.begin_part();
              for (int k = 0; k <= levels; ++k) {
                const double z = k * pitch;
                add_block(out, turned, {-w + m, -w, z}, {w - m, -w + m, z + m}, tones, tones);
                out.begin_part();
              }
              for (int k = 0; k < levels; ++k) {
                const double z0 = k * pitch + m, z1 = (k + 1) * pitch;
                const double x0 = -w + m, x1 = w - m, d = m;
                std::vector<dvec2> brace{{x0, z0}, {x0 + d, z0}, {x1, z1}, {x1 - d, z1}};
                if (k % 2) brace = {{x1 - d, z0}, {x1, z0}, {x0 + d, z1}, {x0, z1}};
                // In the plane of x and z; e1 x e2 = -y, so depth d runs toward -y.
                add_extrusion(out, turned, dvec3(0.0), {1, 0, 0}, {0, 0, 1}, brace, w - 0.75 * m,
                              w - 0.25 * m, tones, tones);
                out.begin_part();
              }
            }
          }};
}

}  // namespace aeoss
