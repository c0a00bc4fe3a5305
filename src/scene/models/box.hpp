#pragma once
/// A rectangular box in an object's local frame, as six faces wound outward.
#include "scene/model_book.hpp"

namespace aeoss {

/// Adds the box [-length/2, length/2] x [-width/2, width/2] x [base, top] (local
/// metres), its top face in `top` tones and its four sides and bottom in `sides`.
void add_box(SolidBuilder& out, const Placement& place, double length, double width, double base,
             double top, const FourTones& top_tones, const FourTones& side_tones);

}  // namespace aeoss
