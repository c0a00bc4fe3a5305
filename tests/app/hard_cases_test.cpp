// Where projection and scan conversion usually fail, the renderer gives a finite image
// with no NaN and no crack: narrow and wide fields of view, faces edge-on, slivers,
// corners on the eye plane, a scene far from its origin, the sensor inside a building.
#include <catch2/catch.hpp>
#include <cmath>

#include "app/pipeline.hpp"
#include "scene/models/box.hpp"
#include "sensor/sensor.hpp"

using namespace aeoss;

namespace {

/// Ground of 20 × 20 tiles of 50 m sharing their corners, and two buildings, shifted
/// by `offset` metres (to put the scene far from its origin).
Environment tiled_scene(const dvec3& offset = dvec3(0.0)) {
  Environment env;
  env.objects.push_back({"ground", {}, Layer::terrain});
  {
    SolidBuilder out(env, 0, {}, "ground");
    for (int j = -10; j < 10; ++j)
      for (int i = -10; i < 10; ++i) {
        const double x0 = i * 50.0, y0 = j * 50.0;
        out.add_face({offset + dvec3(x0, y0, 0), offset + dvec3(x0 + 50, y0, 0),
                      offset + dvec3(x0 + 50, y0 + 50, 0), offset + dvec3(x0, y0 + 50, 0)},
                     FourTones{120, 90, 70, 60});
      }
    finish_object(env, 0);
  }
  const FourTones roof{230, 150, 40, 35}, walls{140, 100, 160, 150};
  env.objects.push_back({"hall", {}, Layer::solid});
  {
    SolidBuilder out(env, 1, {}, "hall");
    add_box(out, Placement{offset + dvec3(0, 100, 0), 0.0}, 40, 20, 0, 12, roof, walls);
    finish_object(env, 1);
  }
  env.objects.push_back({"sliver", {}, Layer::solid});
  {
    SolidBuilder out(env, 2, {}, "sliver");
    add_box(out, Placement{offset + dvec3(60, 80, 0), 30.0}, 100, 0.001, 0, 5, roof, walls);
    finish_object(env, 2);
  }
  return env;
}

FrameSpec spec_looking(const dvec3& from, const dvec3& at, double fov_h, double fov_v, int w = 160,
                       int h = 120) {
  FrameSpec s;
  s.camera.position = from;
  const dvec3 u = glm::normalize(at - from);
  dvec3 v = glm::cross(u, dvec3(0, 0, 1));
  v = glm::length(v) < 1e-9 ? dvec3(1, 0, 0) : glm::normalize(v);
  s.camera.axes = dmat3(u, v, glm::cross(v, u));
  s.camera.tan_half_h = std::tan(fov_h * degrees / 2);
  s.camera.tan_half_v = std::tan(fov_v * degrees / 2);
  s.camera.width = w;
  s.camera.height = h;
  s.camera.near = 0.5;
  s.conditions.fog = {150.0, 5000.0};
  s.conditions.sky_tone = 150.0;
  sensor_preset("visual", s.sensor);
  return s;
}

/// Renders anti-aliased and point sampled; checks finiteness; returns the two frames.
std::pair<RenderedFrame, RenderedFrame> render_both(const Environment& env, FrameSpec spec) {
  spec.render.antialias = true;
  RenderedFrame aa = render_frame(env, spec);
  spec.render.antialias = false;
  RenderedFrame point = render_frame(env, spec);
  for (const RenderedFrame* f : {&aa, &point}) {
    for (float t : f->tones.tone.pixels) REQUIRE(std::isfinite(t));
    for (float d : f->tones.depth.pixels) REQUIRE(!std::isnan(d));
    for (float c : f->tones.coverage.pixels) REQUIRE((c >= 0.0f && c <= 1.0f + 1e-5f));
  }
  return {std::move(aa), std::move(point)};
}

/// Every element whose whole footprint lies on the tiles sees the ground: no crack.
void require_no_crack(const RenderedFrame& aa, const RenderedFrame& point, const FrameSpec& s) {
  const Camera& c = s.camera;
  // Whether the ray through image point (px, py) meets the ground within the tiles.
  auto on_tiles = [&](double px, double py) {
    const double sx = (px * 2.0 / c.width - 1.0) * c.tan_half_h;
    const double sy = (1.0 - py * 2.0 / c.height) * c.tan_half_v;
    const dvec3 dir = c.axes[0] + sx * c.axes[1] + sy * c.axes[2];
    if (dir.z >= 0.0) return false;
    const dvec3 hit = c.position + (-c.position.z / dir.z) * dir;
    return std::abs(hit.x) < 499.0 && std::abs(hit.y) < 499.0;
  };
  int checked = 0;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      if (!on_tiles(x, y) || !on_tiles(x + 1, y) || !on_tiles(x, y + 1) || !on_tiles(x + 1, y + 1))
        continue;
      INFO("element " << x << ", " << y);
      REQUIRE(point.tones.face.at(x, y) != no_face);
      REQUIRE(aa.tones.coverage.at(x, y) == Approx(1.0f).margin(1e-4));
      ++checked;
    }
  CHECK(checked > 100);
}

}  // namespace

TEST_CASE("narrow (0.1 degree) and wide (120 degree) fields of view", "[hard]") {
  const Environment env = tiled_scene();
  const FrameSpec narrow = spec_looking({0, -2000, 300}, {0, 100, 6}, 0.1, 0.075);
  const auto [aa_n, point_n] = render_both(env, narrow);
  int hall = 0;
  for (unsigned f : point_n.tones.face.pixels) hall += f != no_face && env.faces[f].object == 1;
  CHECK(hall > 1000);  // the hall fills most of the narrow view
  const FrameSpec wide = spec_looking({0, -150, 40}, {0, 100, 0}, 120.0, 90.0);
  const auto [aa_w, point_w] = render_both(env, wide);
  require_no_crack(aa_w, point_w, wide);
}

TEST_CASE("faces seen edge-on and sliver polygons", "[hard]") {
  const Environment env = tiled_scene();
  // Eye exactly at roof height: the roof is edge-on; the sliver is 1 mm thick.
  const FrameSpec s = spec_looking({-30, -60, 12}, {20, 100, 12}, 40.0, 30.0);
  const auto [aa, point] = render_both(env, s);
  require_no_crack(aa, point, spec_looking({-30, -60, 12}, {20, 100, 12}, 40.0, 30.0));
}

TEST_CASE("corners exactly on the eye plane", "[hard]") {
  const Environment env = tiled_scene();
  // Looking east from (−20, 90): the hall's western corners (x = −20) have u = 0.
  const FrameSpec s = spec_looking({-20, 90, 6}, {500, 90, 6}, 90.0, 60.0);
  render_both(env, s);
  // Looking north from y = 0, a row of tile corners lies on the eye plane.
  const FrameSpec t = spec_looking({25, 0, 30}, {25, 400, 0}, 100.0, 75.0);
  const auto [aa, point] = render_both(env, t);
  require_no_crack(aa, point, t);
}

TEST_CASE("a scene 5000 km from its origin renders as it does at the origin", "[hard]") {
  const dvec3 far(5.0e6, 0.0, 0.0);
  const Environment near_env = tiled_scene(), far_env = tiled_scene(far);
  const FrameSpec at_origin = spec_looking({0, -400, 150}, {0, 100, 0}, 30.0, 22.5);
  FrameSpec far_away = at_origin;
  far_away.camera.position += far;
  const auto [aa0, point0] = render_both(near_env, at_origin);
  const auto [aa1, point1] = render_both(far_env, far_away);
  int same = 0;
  for (std::size_t i = 0; i < point0.tones.face.size(); ++i)
    same += point0.tones.face.pixels[i] == point1.tones.face.pixels[i];
  CHECK(same >= static_cast<int>(0.999 * static_cast<double>(point0.tones.face.size())));
  double worst = 0.0;
  for (std::size_t i = 0; i < aa0.tones.tone.size(); ++i)
    worst = std::max(
        worst, static_cast<double>(std::abs(aa0.tones.tone.pixels[i] - aa1.tones.tone.pixels[i])));
  CHECK(worst < 1.0);
}

TEST_CASE("the sensor inside a building sees out through its walls", "[hard]") {
  const Environment env = tiled_scene();
  // Inside the hall: every wall has its back to the sensor, so all are culled.
  const FrameSpec s = spec_looking({0, 100, 6}, {0, 400, 3}, 60.0, 45.0);
  const auto [aa, point] = render_both(env, s);
  for (unsigned f : point.tones.face.pixels) CHECK((f == no_face || env.faces[f].object != 1));
}
