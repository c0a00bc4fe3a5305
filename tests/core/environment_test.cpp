#include "core/environment.hpp"

#include <catch2/catch.hpp>
#include <limits>

using namespace aeoss;

TEST_CASE("height_at clamps far and non-finite points to the grid's edge", "[environment]") {
  // 3 x 2 samples, 10 m apart, south-west corner at (-10, -5): heights 1..6.
  HeightField f;
  f.west = -10.0, f.south = -5.0, f.spacing = 10.0, f.columns = 3, f.rows = 2;
  f.heights = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  CHECK(f.height_at(-10.0, -5.0) == 1.0);
  CHECK(f.height_at(0.0, 0.0) == Approx(3.5));  // bilinear inside
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Far points: the nearest edge's heights.
  CHECK(f.height_at(-1e308, -1e308) == 1.0);
  CHECK(f.height_at(1e308, 1e308) == 6.0);
  CHECK(f.height_at(2147483647.0, -5.0) == 3.0);
  CHECK(f.height_at(-2147483649.0, 5.0) == 4.0);
  CHECK(f.height_at(-inf, inf) == 4.0);
  CHECK(f.height_at(inf, -inf) == 3.0);
  // NaN reads as the south-west edge, never as an index outside the grid.
  CHECK(f.height_at(nan, -5.0) == 1.0);
  CHECK(f.height_at(10.0, nan) == 3.0);
  CHECK(f.height_at(nan, nan) == 1.0);
  // A tiny spacing makes (east - west) / spacing overflow to ±inf: still the edge.
  f.spacing = 1e-300;
  CHECK(f.height_at(-1e308, 0.0) == 4.0);
  CHECK(f.height_at(1e308, -1e308) == 3.0);
}

TEST_CASE("a grid's copies share its heights until one of them changes", "[environment]") {
  HeightField a;
  a.columns = 3, a.rows = 1;
  a.heights = {1.0, 2.0, 3.0};
  const HeightField b = a;  // a frame's environment copies the scene's
  CHECK(b.heights.values().data() == a.heights.values().data());
  HeightField c = a;
  c.heights[1] = 20.0;  // writing through a shared copy makes it its own
  CHECK(c.heights.values().data() != a.heights.values().data());
  CHECK(a.heights[1] == 2.0);
  CHECK(b.heights[1] == 2.0);
  CHECK(c.heights[1] == 20.0);
  for (double& h : a.heights) h += 1.0;  // and so does iterating to write
  CHECK(b.heights[0] == 1.0);
  CHECK(a.heights[0] == 2.0);
  CHECK(a.heights == HeightField{0, 0, 1, 3, 1, {2.0, 3.0, 4.0}}.heights);
  HeightField empty;
  CHECK(empty.heights.empty());
  empty.heights.push_back(5.0);
  CHECK(empty.heights.size() == 1);
}
