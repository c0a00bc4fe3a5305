#include <catch2/catch.hpp>
#include <span>
#include <vector>

#include "illuminate/illuminate.hpp"
#include "scan/scan.hpp"
#include "scene/models/box.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

/// A 20 m wide, 10 m tall box whose south face is at north = -5, seen from 100 m south
/// of that face at half its height, looking north.
struct BoxScene {
  Environment env;
  Camera camera;
  BoxScene() {
    env.objects.push_back({"box", {}, Layer::solid});
    SolidBuilder out(env, 0, {}, "box");
    Placement place;  // heading 0: local x (length) runs north
    add_box(out, place, 10.0, 20.0, 0.0, 10.0, FourTones{200, 100, 50, 40},
            FourTones{150, 90, 60, 50});
    finish_object(env, 0);
    camera.position = {0.0, -105.0, 5.0};
    camera.axes = dmat3(dvec3(0, 1, 0), dvec3(1, 0, 0), dvec3(0, 0, 1));  // u north, v east, w up
    camera.tan_half_h = 0.2;
    camera.tan_half_v = 0.15;
    camera.width = 200;
    camera.height = 150;
    camera.near = 1.0;
  }
};

}  // namespace

TEST_CASE("vertices project by the tangent formula", "[view]") {
  const BoxScene s;
  const dvec3 p = to_station(s.camera, {10.0, -5.0, 10.0});
  CHECK(p.x == Approx(100.0));
  CHECK(p.y == Approx(10.0));
  CHECK(p.z == Approx(5.0));
  const ScreenVertex v = project(s.camera, p);
  // x = (v/u / tan_h + 1) * W/2,  y = (1 - w/u / tan_v) * H/2
  CHECK(v.x == Approx((0.1 / 0.2 + 1) * 100).epsilon(1e-12));
  CHECK(v.y == Approx((1 - 0.05 / 0.15) * 75).epsilon(1e-12));
}

TEST_CASE("a box at a known place covers the pixel rectangle the tangents predict",
          "[view][scan]") {
  const BoxScene s;
  Conditions c;
  c.fog.half_distance = 1e9;
  const View view = build_view(s.env, face_tones(s.env, c), s.camera);
  CHECK(view.stats.kept == 1);  // only the south face is seen
  CHECK(view.stats.culled_back == 5);
  const ToneFrame frame = expand(assemble(view, s.camera), view, s.camera, c);
  int x0 = 1000, x1 = -1, y0 = 1000, y1 = -1;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x)
      if (frame.face.at(x, y) != no_face) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  // Face spans x in [-10, 10] m, z in [0, 10] m at 100 m: tangents ±0.1 and ±0.05.
  CHECK(std::abs(x0 - 50) <= 1);
  CHECK(std::abs(x1 - 149) <= 1);
  CHECK(std::abs(y0 - 50) <= 1);
  CHECK(std::abs(y1 - 99) <= 1);
  // Depth at the centre is the straight-line distance to the face.
  CHECK(frame.depth.at(100, 75) ==
        Approx(100.0 * std::sqrt(1 + std::pow(0.2 / 200, 2) + std::pow(0.15 / 150, 2)))
            .epsilon(1e-5));
}

TEST_CASE("faces behind the sensor are clipped away, not projected", "[view]") {
  BoxScene s;
  s.camera.axes = dmat3(dvec3(0, -1, 0), dvec3(-1, 0, 0), dvec3(0, 0, 1));  // looking south
  const View view = build_view(s.env, std::vector<float>(s.env.faces.size(), 100.0f), s.camera);
  CHECK(view.polygons.empty());
  CHECK(view.stats.culled_cluster == 6);  // culled by its bounds before any face is touched
}

TEST_CASE("a face reaching behind the sensor is clipped before division", "[view]") {
  // Ground under and around a camera 10 m up looking north along the horizon: corners
  // behind the sensor (u < 0) and on its eye plane (u = 0) must never be divided by.
  Environment env;
  env.objects.push_back({"ground", {}, Layer::terrain});
  SolidBuilder out(env, 0, {}, "ground");
  out.add_face({{-1000, 0, 0}, {1000, 0, 0}, {1000, 1000, 0}, {-1000, 1000, 0}}, FourTones{});
  out.add_face({{-1000, -1000, 0}, {1000, -1000, 0}, {1000, 0, 0}, {-1000, 0, 0}}, FourTones{});
  finish_object(env, 0);
  Camera c;
  c.position = {0.0, 0.0, 10.0};
  c.axes = dmat3(dvec3(0, 1, 0), dvec3(1, 0, 0), dvec3(0, 0, 1));
  c.tan_half_h = c.tan_half_v = 0.5;
  c.width = c.height = 64;
  c.near = 1.0;
  const View view = build_view(env, std::vector<float>(2, 100.0f), c);
  REQUIRE(view.polygons.size() == 1);  // the southern face lies wholly behind the near plane
  CHECK(view.stats.culled_outside == 1);
  for (const ScreenVertex& v : view.polygons[0].corners) {
    CHECK(std::isfinite(v.x));
    CHECK(v.x >= -1e-9);
    CHECK(v.x <= 64 + 1e-9);
    CHECK(v.y >= 32 - 1e-9);  // ground is below the horizon (the image's middle row)
    CHECK(v.y <= 64 + 1e-9);
  }
}

TEST_CASE("objects below the projected-size threshold are dropped and counted", "[view]") {
  BoxScene s;  // the box spans 20 m; from 100 m that is 0.2 / 0.4 * 200 = 100 elements
  ViewOptions o;
  o.min_object_pixels = 90.0;
  CHECK(build_view(s.env, std::vector<float>(6, 1.0f), s.camera, o).stats.kept == 1);
  s.camera.position.y = -1105.0;  // ten times farther: about 10 elements
  const View far = build_view(s.env, std::vector<float>(6, 1.0f), s.camera, o);
  CHECK(far.stats.kept == 0);
  CHECK(far.stats.dropped == 6);
  o.min_object_pixels = 5.0;
  CHECK(build_view(s.env, std::vector<float>(6, 1.0f), s.camera, o).stats.kept == 1);
}

TEST_CASE("Corners keep every corner, in place and on the heap, through copies and moves") {
  // Bit-exact comparison of a Corners with the corners pushed so far, by every accessor.
  auto same = [](const Corners& c, const std::vector<ScreenVertex>& expected) {
    REQUIRE(c.size() == expected.size());
    REQUIRE(c.empty() == expected.empty());
    const std::span<const ScreenVertex> s = c;
    REQUIRE(s.size() == expected.size());
    std::size_t k = 0;
    for (const ScreenVertex& v : c) {
      REQUIRE(v.x == expected[k].x);
      REQUIRE(v.y == expected[k].y);
      REQUIRE(v.tone == expected[k].tone);
      REQUIRE(c[k].x == expected[k].x);
      REQUIRE(s[k].y == expected[k].y);
      ++k;
    }
    REQUIRE(k == expected.size());
  };
  std::vector<ScreenVertex> expected;
  Corners c;
  same(c, expected);
  for (int i = 0; i < 3 * static_cast<int>(Corners::inline_capacity); ++i) {
    const ScreenVertex v{0.5 + 1.25 * i, 100.0 - 2.5 * i, static_cast<float>(i) + 0.25f};
    c.push_back(v);
    expected.push_back(v);
    same(c, expected);
    Corners copy(c);
    same(copy, expected);
    Corners moved(std::move(copy));
    same(moved, expected);
    Corners assigned;
    assigned.push_back({-1.0, -1.0, -1.0f});
    assigned = moved;
    same(assigned, expected);
    Corners move_assigned;
    for (int k = 0; k < 2 * static_cast<int>(Corners::inline_capacity); ++k)
      move_assigned.push_back({-2.0, -2.0, -2.0f});
    move_assigned = std::move(assigned);
    same(move_assigned, expected);
    const Corners from_vector = expected;
    same(from_vector, expected);
    Corners vector_assigned;
    vector_assigned = expected;
    same(vector_assigned, expected);
  }
  c.clear();
  same(c, {});
  c.push_back(expected[5]);
  same(c, {expected[5]});
}
