/// Model book page `sign`: a sign board on two posts, its face across the heading.
///
///     size = { width = 4.0, height = 2.0, clearance = 2.0 }  # board width and height, and the
///                                                           # posts' height under it; metres > 0
///     thickness = 0.2      # board thickness, metres (default 0.2)
///     post      = 0.2      # post cross-section side, metres (default 0.2; < width / 2)
///     tones.board = { ... }  # (default 220/160/80/70)
///     tones.posts = { ... }  # (default 120/90/110/100)
///
/// Three convex parts (two posts, the board resting on them), 18 faces. The board's
/// faces look along the heading and against it.
#include "scene/shapes.hpp"

namespace aeoss {

ModelPage sign_page() {
  return {"sign", "sign board on two posts", Layer::solid,
          [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
            const TomlTable size = object.table("size");
            const double width = size.number("width", positive);
            const double height = size.number("height", positive);
            const double clearance = size.number("clearance", positive);
            size.finish();
            const double thickness = object.number_or("thickness", 0.2, positive);
            const double post = object.number_or("post", 0.2, positive);
            if (post >= width / 2) object.fail("post", "must be less than half the board's width");
            const FourTones board = read_tone_group_or(object, "board", {220, 160, 80, 70});
            const FourTones posts = read_tone_group_or(object, "posts", {120, 90, 110, 100});
            finish_tones(object);
            const double y = width / 2 - post;  // post centres, inset from the board's ends
            for (double side : {-1.0, 1.0}) {
              add_block(out, place, {-post / 2, side * y - post / 2, 0.0},
                        {post / 2, side * y + post / 2, clearance}, posts, posts);
              out.begin_part();
            }
            add_block(out, place, {-thickness / 2, -width / 2, clearance},
                      {thickness / 2, width / 2, clearance + height}, board, board);
          }};
}

}  // namespace aeoss
