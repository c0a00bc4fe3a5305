#include <catch2/catch.hpp>

#include "app/pipeline.hpp"

using namespace aeoss;

TEST_CASE("frame selections in the render-farm syntax", "[app][frames]") {
  using V = std::vector<int>;
  CHECK(parse_frame_selection("all", 4) == V{1, 2, 3, 4});
  CHECK(parse_frame_selection("2-4", 10) == V{2, 3, 4});
  CHECK(parse_frame_selection("1-10x3", 10) == V{1, 4, 7, 10});
  CHECK(parse_frame_selection("7,9,2-3", 10) == V{2, 3, 7, 9});
  CHECK(parse_frame_selection("3,3,2-3", 10) == V{2, 3});
  CHECK_THROWS_WITH(parse_frame_selection("0-3", 10), "\"0\" is not a frame number (1 or more)");
  CHECK_THROWS_WITH(parse_frame_selection("5-11", 10),
                    "frame 11 is beyond the sequence's 10 frames");
  CHECK_THROWS_WITH(parse_frame_selection("5-2", 10), "range 5-2 runs backwards");
  CHECK_THROWS_WITH(parse_frame_selection("1-4x0", 10), "\"0\" is not a step (1 or more)");
  CHECK_THROWS_WITH(parse_frame_selection("a", 10), "\"a\" is not a frame number (1 or more)");
}
