#include "raycast/raycast.hpp"

#include <catch2/catch.hpp>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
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
