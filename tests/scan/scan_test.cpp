#include "scan/scan.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace aeoss;

namespace {

Camera test_camera(int w, int h) {
  Camera c;
  c.width = w;
  c.height = h;
  c.tan_half_h = 0.5;
  c.tan_half_v = 0.5;
  c.near = 0.1;
  return c;
}

/// A polygon facing the sensor at depth u = depth (plane u = depth).
ProjectedPolygon screen_polygon(std::vector<ScreenVertex> corners, std::uint32_t face,
                                double depth) {
  ProjectedPolygon p;
  p.corners = std::move(corners);
  p.face = face;
  p.tone = 100.0f;
  p.normal = {-1.0, 0.0, 0.0};
  p.offset = -depth;
  return p;
}

}  // namespace

TEST_CASE("polygons sharing an edge cover every pixel exactly once", "[scan][fill]") {
  // A fan of triangles around an off-grid centre, drawn one at a time and summed.
  const int w = 64, h = 48;
  const ScreenVertex centre{31.37, 23.81};
  std::vector<ScreenVertex> ring;
  for (int i = 0; i < 11; ++i) {
    const double a = 2 * 3.14159265358979 * i / 11 + 0.1;
    ring.push_back({centre.x + 20.3 * std::cos(a), centre.y + 17.7 * std::sin(a)});
  }
  std::vector<int> count(w * h, 0);
  for (int i = 0; i < 11; ++i) {
    View view;
    view.polygons.push_back(screen_polygon({centre, ring[i], ring[(i + 1) % 11]}, 0, 10.0));
    const VideoAssembler vas = assemble(view, test_camera(w, h));
    for (int y = 0; y < h; ++y)
      for (const Span& s : vas.line(y))
        for (int x = s.first; x < s.first + s.count; ++x) ++count[y * w + x];
  }
  // Drawn as one convex polygon, the ring gives the union; every pixel of it once.
  View whole;
  whole.polygons.push_back(screen_polygon(ring, 0, 10.0));
  const VideoAssembler all = assemble(whole, test_camera(w, h));
  std::vector<int> inside(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (const Span& s : all.line(y))
      for (int x = s.first; x < s.first + s.count; ++x) inside[y * w + x] = 1;
  int covered = 0;
  for (int i = 0; i < w * h; ++i) {
    REQUIRE(count[i] <= 1);
    CHECK(count[i] == inside[i]);
    covered += count[i];
  }
  CHECK(covered > 800);
}

TEST_CASE("the Video Assembler writes front to back and never twice", "[scan]") {
  View view;
  view.polygons.push_back(screen_polygon({{10, 10}, {30, 10}, {30, 30}, {10, 30}}, 1, 5.0));
  view.polygons.push_back(screen_polygon({{0, 0}, {40, 0}, {40, 40}, {0, 40}}, 2, 50.0));
  const VideoAssembler vas = assemble(view, test_camera(40, 40));
  const auto line = vas.line(20);
  REQUIRE(line.size() == 3);  // far, near, far
  CHECK(line[0].first == 0);
  CHECK(line[0].count == 10);
  CHECK(line[1].first == 10);
  CHECK(line[1].count == 20);
  CHECK(line[1].polygon == 0);
  CHECK(line[2].first == 30);
  CHECK(line[2].count == 10);
}

TEST_CASE("fog at the half distance moves a tone halfway to the fog tone", "[scan][fog]") {
  CHECK(fog_factor(0.0, 1000.0) == 1.0);
  CHECK(fog_factor(1000.0, 1000.0) == Approx(0.5));
  CHECK(fog_factor(2000.0, 1000.0) == Approx(0.25));
  const Camera camera = test_camera(21, 21);
  View view;
  // A wall 1000 m ahead filling the view; the centre element's ray is the boresight.
  view.polygons.push_back(screen_polygon({{0, 0}, {21, 0}, {21, 21}, {0, 21}}, 0, 1000.0));
  view.polygons[0].tone = 200.0f;
  Conditions c;
  c.fog = {100.0, 1000.0};
  const ToneFrame frame = expand(assemble(view, camera), view, camera, c);
  CHECK(frame.depth.at(10, 10) == Approx(1000.0));
  CHECK(std::abs(frame.tone.at(10, 10) - 150.0) <= 0.5);
  // Off-axis elements are farther, so fogged more.
  CHECK(frame.tone.at(0, 0) < frame.tone.at(10, 10));
  CHECK(frame.depth.at(0, 0) == Approx(1000.0 * std::sqrt(1 + 2 * std::pow(0.5 * 20.0 / 21, 2))));
}

TEST_CASE("elements no face covers show the sky", "[scan]") {
  const Camera camera = test_camera(8, 8);
  const View view;
  Conditions c;
  c.sky_tone = 42.0;
  const ToneFrame frame = expand(assemble(view, camera), view, camera, c);
  for (float t : frame.tone.pixels) CHECK(t == 42.0f);
  for (unsigned f : frame.face.pixels) CHECK(f == no_face);
}
