#include "raycast/raycast.hpp"

#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "../test_util.hpp"
#include "core/toml_reader.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/visibility_compare.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

TEST_CASE("Embree and the scan-line renderer agree on the tiny scene", "[raycast]") {
  const FlightPath path = read_flight_path(test::source_dir() / "tests/cases/tiny/fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster caster(env);
  for (int f = 1; f <= path.frame_count; ++f) {
    const FrameSpec spec = frame_spec(path, env, f);
    const View view = build_view(env, scene_tones(env, spec.conditions), spec.camera);
    const ToneFrame frame =
        expand(assemble(view, spec.camera, false), view, spec.camera, spec.conditions);
    const Visibility seen = caster.cast(spec.camera);
    CHECK(face_agreement(frame.face, seen.face) >= 0.99);
    // Where both see the same face, both measure the same distance.
    for (std::size_t i = 0; i < seen.face.size(); ++i)
      if (seen.face.pixels[i] == frame.face.pixels[i] && seen.face.pixels[i] != no_face)
        REQUIRE(seen.depth.pixels[i] == Approx(frame.depth.pixels[i]).epsilon(1e-3));
  }
}

TEST_CASE("back faces are not hit", "[raycast]") {
  // One upward-facing square; a camera below it looking up sees nothing.
  Environment env;
  env.vertices = {{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}};
  Face f;
  f.vertices = {0, 1, 2, 3};
  f.normal = {0, 0, 1};
  env.faces.push_back(f);
  env.objects.push_back({"sq", {}, Layer::terrain, 0, 1});
  const RayCaster caster(env);
  Camera c;
  c.width = c.height = 4;
  c.tan_half_h = c.tan_half_v = 0.1;
  c.position = {0, 0, -50};
  c.axes = dmat3(dvec3(0, 0, 1), dvec3(1, 0, 0), dvec3(0, -1, 0));  // looking up
  for (unsigned id : caster.cast(c).face.pixels) CHECK(id == no_face);
  c.position = {0, 0, 50};
  c.axes = dmat3(dvec3(0, 0, -1), dvec3(1, 0, 0), dvec3(0, 1, 0));  // looking down
  const Visibility v = caster.cast(c);
  for (unsigned id : v.face.pixels) CHECK(id == 0u);
  CHECK(v.depth.at(1, 1) == Approx(50.0 * std::sqrt(1 + 2 * 0.025 * 0.025)).epsilon(1e-5));
}

namespace {

/// One upward square face, x in [x0, x1], y in [-100, 100], on the plane z = 0.
Environment ground_square(double x0, double x1) {
  Environment env;
  env.vertices = {{x0, -100, 0}, {x1, -100, 0}, {x1, 100, 0}, {x0, 100, 0}};
  Face f;
  f.vertices = {0, 1, 2, 3};
  f.normal = {0, 0, 1};
  env.faces.push_back(f);
  env.objects.push_back({"sq", {}, Layer::terrain, 0, 1});
  return env;
}

/// Looking straight down from 10 m, v east, w north.
Camera down_camera(int width, int height, double tan_half) {
  Camera c;
  c.width = width;
  c.height = height;
  c.tan_half_h = c.tan_half_v = tan_half;
  c.position = {0, 0, 10};
  c.axes = dmat3(dvec3(0, 0, -1), dvec3(1, 0, 0), dvec3(0, 1, 0));
  return c;
}

}  // namespace

TEST_CASE("supersampled coverage and tone match the exact area", "[raycast]") {
  // Element x spans ground east 10·0.1·(x/2 − 1) .. : elements are 0.5 m wide, element 1
  // from −0.5 to 0 m. The square starts at −0.25 m, halfway across element 1.
  const Environment env = ground_square(-0.25, 100.0);
  const RayCaster caster(env);
  const Camera c = down_camera(4, 4, 0.1);
  const SampleTones tones{{200.0f}, 40.0f, {0.0, INFINITY}};
  const Supersampled s = caster.cast_supersampled(c, 4, &tones);
  for (int y = 0; y < 4; ++y) {
    CHECK(s.coverage.fraction(0, y, 0) == 0.0);
    CHECK(s.coverage.fraction(1, y, 0) == 0.5);
    CHECK(s.coverage.fraction(1, y, no_face) == 0.5);
    CHECK(s.coverage.fraction(2, y, 0) == 1.0);
    CHECK(s.tone.at(0, y) == 40.0f);
    CHECK(s.tone.at(1, y) == Approx(120.0));
    CHECK(s.tone.at(3, y) == Approx(200.0));
    CHECK(s.majority.at(3, y) == 0u);
    CHECK(s.majority.at(0, y) == no_face);
    // A tie (8 and 8) goes to the lower id: the face.
    CHECK(s.majority.at(1, y) == 0u);
    std::uint32_t sum = 0;
    for (const FaceShare& share : s.coverage.at(1, y)) sum += share.samples;
    CHECK(sum == 16u);
  }
  // With fog, each sample moves toward the fog tone by exp(−ln2·d/half): at d = 10 m
  // and half = 10 m, halfway.
  const SampleTones fogged{{200.0f}, 40.0f, {100.0, 10.0}};
  const Camera narrow = down_camera(1, 1, 1e-4);
  CHECK(caster.cast_supersampled(narrow, 2, &fogged).tone.at(0, 0) == Approx(150.0).epsilon(1e-4));
  // One ray per element is the centre ray.
  const Supersampled one = caster.cast_supersampled(c, 1);
  CHECK(one.majority == caster.cast(c).face);
  CHECK(one.tone.size() == 0);
  CHECK_THROWS_AS(caster.cast_supersampled(c, 0), std::invalid_argument);
}

TEST_CASE("the cast is the same for any thread count; packets agree with single rays",
          "[raycast]") {
  const FlightPath path = read_flight_path(test::source_dir() / "tests/cases/tiny/fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster caster(env);
  // An odd size, so packets and tiles are cut at the image's edges.
  FrameSpec spec = frame_spec(path, env, 3);
  spec.camera.width = 101;
  spec.camera.height = 77;
  const Visibility packets = caster.cast(spec.camera, RayMode::packets);
  const Visibility single = caster.cast(spec.camera, RayMode::single);
  CHECK(face_agreement(packets.face, single.face) >= 0.999);
  Visibility one_thread;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = caster.cast(spec.camera);
  }
  CHECK(one_thread.face == packets.face);
  CHECK(one_thread.depth == packets.depth);
  std::set<unsigned> faces(packets.face.pixels.begin(), packets.face.pixels.end());
  CHECK(faces.size() > 5);
}

TEST_CASE("the anchored scene keeps its precision 5 000 km from the origin", "[raycast]") {
  // The tiny scene's hall and shed, moved 5 000 km east in the origin's tangent plane,
  // seen from 300 m. (No flight path reaches that far: the camera would be 1 700 km up.)
  const std::string scene = R"(
[scene]
name = "far"
origin = { lat = 30.47, lon = -86.53, height = 20.0 }
[terrain]
size = { east = 10010000.0, north = 4000.0 }
tones = { day_bright = 110, day_dark = 90, night_bright = 70, night_dark = 60 }
[[object]]
model = "box_building"
name = "hall"
at = { east = 5000000.0, north = 0.0 }
heading = 20.0
size = { length = 40.0, width = 20.0, height = 10.0 }
tones.roof  = { day_bright = 230, day_dark = 150, night_bright = 40, night_dark = 35 }
tones.walls = { day_bright = 140, day_dark = 100, night_bright = 160, night_dark = 150 }
[[object]]
model = "box_building"
name = "shed"
at = { east = 5000060.0, north = 40.0 }
size = { length = 12.0, width = 8.0, height = 4.0 }
tones.roof  = { day_bright = 200, day_dark = 120, night_bright = 60, night_dark = 50 }
tones.walls = { day_bright = 170, day_dark = 110, night_bright = 120, night_dark = 110 }
)";
  const Environment env = compile_scene(read_toml_text(scene, "far.toml"));
  Camera c;
  c.width = 160;
  c.height = 120;
  c.tan_half_h = std::tan(10.0 * degrees);
  c.tan_half_v = std::tan(7.5 * degrees);
  c.position = {5000000.0 - 20.0, -250.0, 150.0};
  const dvec3 u = glm::normalize(dvec3(5000020.0, 10.0, 3.0) - c.position);
  const dvec3 v = glm::normalize(glm::cross(u, dvec3(0, 0, 1)));
  c.axes = dmat3(u, v, glm::cross(v, u));
  const View view = build_view(env, std::vector<float>(env.faces.size(), 100.0f), c);
  const ToneFrame scan = expand(assemble(view, c, false), view, c, Conditions{});
  const RayCaster anchored(env);
  const RayCaster raw(env, dvec3(0.0));
  CHECK(glm::length(anchored.anchor() - dvec3(5000030.0, 20.0, 5.0)) < 30.0);
  const double a = face_agreement(scan.face, anchored.cast(c).face);
  const double b = face_agreement(scan.face, raw.cast(c).face);
  INFO("agreement anchored " << a << ", raw ENU floats " << b);
  CHECK(a >= 0.999);
  CHECK(b < a);
}

TEST_CASE("packets and single rays differ only where a ray grazes an edge", "[raycast]") {
  // The two paths' intersection tests round differently, so a ray through a shared
  // edge may take either face: at most a few elements per frame, never an interior.
  const FlightPath path =
      read_flight_path(test::source_dir() / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster caster(env);
  for (int f = 1; f <= path.frame_count; f += 8) {
    const FrameSpec spec = frame_spec(path, env, f);
    const Visibility packets = caster.cast(spec.camera, RayMode::packets);
    const Visibility single = caster.cast(spec.camera, RayMode::single);
    const Comparison c = compare_visibility(env, packets.face, packets.depth, single);
    INFO("frame " << f);
    CHECK(c.edge_disagreement <= 3);
    CHECK(c.interior_disagreement + c.coplanar == 0);
  }
}
