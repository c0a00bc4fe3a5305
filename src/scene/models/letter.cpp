/// Model book page `letter`: a block letter lying on the ground as a solid, readable
/// from above with its top toward the heading.
///
///     letter = "A"         # one of A E O S I L T H
///     size   = { height = 40.0, width = 30.0, thickness = 6.0 }  # metres > 0: letter height
///                          # (along the heading), width (across it) and how high it stands
///     stroke   = 8.0       # metres, default a fifth of the smaller of height and width
///     segments = 16        # faces per full turn of the round letters (O, S), 8..128 (default 16)
///     tones.top   = { ... }  # (default 230/150/70/60)
///     tones.sides = { ... }  # (default 170/100/90/80)
///
/// A letter's outline is not convex, so it is built of convex prisms that share faces but
/// never interpenetrate (A: two legs, apex and crossbar; E: a stem and three arms; O and
/// S: ring segments), each its own part, so the priority stage orders them exactly. The
/// letter is centred on `at`.
#include <cmath>

#include "scene/shapes.hpp"

namespace aeoss {

namespace {

using Outline = std::vector<dvec2>;

/// Convex pieces of a letter in letter coordinates (u right, w up; centred), metres.
std::vector<Outline> letter_pieces(char c, double h, double w, double t, int segments) {
  const double u0 = -w / 2, u1 = w / 2, w0 = -h / 2, w1 = h / 2;
  auto rect = [](double a0, double b0, double a1, double b1) {
    return Outline{{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}};
  };
  // An elliptical ring's segments between angles a0 and a1 (radians, counter-clockwise).
  auto arc = [&](dvec2 centre, double rx, double ry, double a0, double a1,
                 std::vector<Outline>& out) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) / (2 * pi) * segments)));
    for (int k = 0; k < n; ++k) {
      const double s0 = a0 + (a1 - a0) * k / n, s1 = a0 + (a1 - a0) * (k + 1) / n;
      auto at = [&](double s, double shrink) {
        return centre + dvec2((rx - shrink) * std::cos(s), (ry - shrink) * std::sin(s));
      };
      out.push_back({at(s0, 0), at(s1, 0), at(s1, t), at(s0, t)});
    }
  };
  std::vector<Outline> out;
  switch (c) {
    case 'A': {
      // Outer edges from the bottom corners to the apex; inner edges parallel, a stroke's
      // width in from them, meeting at (0, w1 - d).
      const double tx = t * std::hypot(w / 2, h) / h;  // horizontal width of a leg
      const double d = h * tx / (w / 2);
      out.push_back({{u0, w0}, {u0 + tx, w0}, {0.0, w1 - d}, {0.0, w1}});
      out.push_back({{u1 - tx, w0}, {u1, w0}, {0.0, w1}, {0.0, w1 - d}});
      auto inner = [&](double y) {
        return (u0 + tx) * (1 - (y - w0) / (h - d));
      };  // left inner edge
      const double b0 = w0 + 0.3 * h, b1 = std::min(b0 + t, w1 - d - 0.1 * h);
      out.push_back({{inner(b0), b0}, {-inner(b0), b0}, {-inner(b1), b1}, {inner(b1), b1}});
      break;
    }
    case 'E':
      out.push_back(rect(u0, w0, u0 + t, w1));
      out.push_back(rect(u0 + t, w0, u1, w0 + t));
      out.push_back(rect(u0 + t, -t / 2, u1 - 0.15 * w, t / 2));
      out.push_back(rect(u0 + t, w1 - t, u1, w1));
      break;
    case 'O':
      arc({0, 0}, w / 2, h / 2, 0.0, 2 * pi, out);
      break;
    case 'S': {
      // Two rings whose middle strokes coincide: the upper runs from its right side over the
      // top to its bottom, the lower from its top down its right side round to its left.
      const double ry = (h + t) / 4;
      arc({0, w1 - ry}, w / 2, ry, 0.15 * pi, 1.5 * pi, out);
      arc({0, w0 + ry}, w / 2, ry, 0.5 * pi, -0.85 * pi, out);
      break;
    }
    case 'I':
      out.push_back(rect(-t / 2, w0, t / 2, w1));
      break;
    case 'L':
      out.push_back(rect(u0, w0, u0 + t, w1));
      out.push_back(rect(u0 + t, w0, u1, w0 + t));
      break;
    case 'T':
      out.push_back(rect(-t / 2, w0, t / 2, w1 - t));
      out.push_back(rect(u0, w1 - t, u1, w1));
      break;
    case 'H':
      out.push_back(rect(u0, w0, u0 + t, w1));
      out.push_back(rect(u1 - t, w0, u1, w1));
      out.push_back(rect(u0 + t, -t / 2, u1 - t, t / 2));
      break;
    default:
      break;
  }
  return out;
}

}  // namespace

ModelPage letter_page() {
  return {"letter", "block letter (A E O S I L T H) as a solid on the ground", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const std::string letter = object.string("letter");
            if (letter.size() != 1 || std::string("AEOSILTH").find(letter[0]) == std::string::npos)
              object.fail("letter", "must be one of A E O S I L T H");
            const TomlTable size = object.table("size");
            const double height = size.number("height", positive);
            const double width = size.number("width", positive);
            const double thickness = size.number("thickness", positive);
            size.finish();
            const double stroke =
                object.number_or("stroke", 0.2 * std::min(height, width), positive);
            if (stroke >= 0.4 * std::min(height, width))
              object.fail("stroke", "must be less than 0.4 of the smaller of height and width");
            const int segments = static_cast<int>(object.integer_or("segments", 16, {8, 128}));
            const FourTones top = read_tone_group_or(object, "top", {230, 150, 70, 60});
            const FourTones sides = read_tone_group_or(object, "sides", {170, 100, 90, 80});
            finish_tones(object);
            for (const Outline& piece : letter_pieces(letter[0], height, width, stroke, segments)) {
              // Letter (u right, w up) to local (x = w along the heading, y = -u to the left).
              Outline local;
              for (const dvec2& q : piece) local.emplace_back(q.y, -q.x);
              add_prism(out, place, local, 0.0, thickness, top, sides);
              out.begin_part();
            }
          }};
}

}  // namespace aeoss
