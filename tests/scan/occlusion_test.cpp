// Occlusion culling changes no element: frames of shipped paths rendered with it on and
// off are the same bit for bit, anti-aliased and point sampled, while it does skip
// hidden clusters where there are some (the city and the ridge).
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <string>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

template <typename T>
bool same_bits(const Image<T>& a, const Image<T>& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), sizeof(T) * a.size()) == 0;
}

/// Renders frames of a path with and without occlusion culling; returns the faces the
/// culling skipped over all of them.
long check_path(const std::string& path_file, std::initializer_list<int> frames) {
  const FlightPath path = read_flight_path(test::source_dir() / path_file);
  const Environment env = compile_scene(path.scene);
  long occluded = 0;
  for (const int frame : frames) {
    const FrameSpec spec = frame_spec(path, env, frame);
    const SceneTones tones = scene_tones(env, spec.conditions);
    for (const bool antialias : {true, false}) {
      INFO(path_file << " frame " << frame << (antialias ? " anti-aliased" : " point sampled"));
      const VisibleFrame on = render_visible(env, tones, spec.camera, {}, antialias, true);
      const VisibleFrame off = render_visible(env, tones, spec.camera, {}, antialias, false);
      const ToneFrame a = expand(on.vas, on.view, spec.camera, spec.conditions);
      const ToneFrame b = expand(off.vas, off.view, spec.camera, spec.conditions);
      CHECK(same_bits(a.tone, b.tone));
      CHECK(same_bits(a.depth, b.depth));
      CHECK(same_bits(a.coverage, b.coverage));
      // Face ids name the same faces (polygon indices differ: fewer are projected).
      CHECK(same_bits(a.face, b.face));
      CHECK(off.view.stats.occluded == 0);
      CHECK(on.view.stats.kept + on.view.stats.occluded >= off.view.stats.kept);
      occluded += on.view.stats.occluded;
    }
  }
  return occluded;
}

}  // namespace

TEST_CASE("occlusion culling changes no element of the default fly-in", "[scan][occlusion]") {
  check_path("flightpaths/missile-complex-fly-in.toml", {1, 120, 240});
}

TEST_CASE("occlusion culling changes no element over the city, and skips hidden buildings",
          "[scan][occlusion]") {
  CHECK(check_path("flightpaths/city-block-approach.toml", {1, 60, 120}) > 1000);
}

TEST_CASE("occlusion culling changes no element over the ridge, and skips what it hides",
          "[scan][occlusion]") {
  CHECK(check_path("flightpaths/ridge-crest.toml", {1, 90, 180}) > 1000);
  check_path("tests/cases/ridge-hides-hall/flight.toml", {1, 2, 3});
}

TEST_CASE("occlusion culling changes no element over terrain alone, and skips what hills hide",
          "[scan][occlusion]") {
  // No solids, so no priority tree: the terrain's tiles still go front to back in the
  // quadtree's order, one step each, so that nearer hills can hide farther tiles (drawn
  // as compiled: each tile at its coarsest level).
  CHECK(check_path("flightpaths/valley-wide-low-pass.toml", {1, 95, 190}) > 100);
}
