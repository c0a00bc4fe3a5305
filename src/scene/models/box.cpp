#include "scene/models/box.hpp"

namespace aeoss {

void add_box(SolidBuilder& out, const Placement& place, double length, double width, double base,
             double top, const FourTones& top_tones, const FourTones& side_tones) {
  const double x = length / 2, y = width / 2;
  auto p = [&](double lx, double ly, double lz) { return place.to_enu({lx, ly, lz}); };
  // Local x forward, y left, z up is right-handed, so these windings face outward.
  out.add_face({p(-x, -y, top), p(x, -y, top), p(x, y, top), p(-x, y, top)}, top_tones);
  out.add_face({p(-x, -y, base), p(-x, y, base), p(x, y, base), p(x, -y, base)}, side_tones);
  out.add_face({p(x, -y, base), p(x, y, base), p(x, y, top), p(x, -y, top)}, side_tones);
  out.add_face({p(-x, y, base), p(-x, -y, base), p(-x, -y, top), p(-x, y, top)}, side_tones);
  out.add_face({p(-x, -y, base), p(x, -y, base), p(x, -y, top), p(-x, -y, top)}, side_tones);
  out.add_face({p(x, y, base), p(-x, y, base), p(-x, y, top), p(x, y, top)}, side_tones);
}

}  // namespace aeoss
