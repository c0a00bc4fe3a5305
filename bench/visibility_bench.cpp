// Frames 2 + 3 (lazy priority order, occlusion culling, scan) on the shipped paths'
// first, middle and last frames at 640×480 on one thread, anti-aliased and point sampled,
// with occlusion culling on and off, beside Embree on the same frames (the cross-check's
// caster, and plain Embree: coherent 16-ray packets, default scene flags):
// BM_frames23[_point][_no_occlusion]/<path>/<frame>, BM_embree_1thread/..., BM_embree_plain/....
// BM_priority_order/... times the priority order alone (the ViewBuilder's construction).
// A path over terrain with levels (valley-wide-low-pass) is drawn from each frame's own
// terrain; BM_frame_terrain/... times building it (selection and faces).
// Compare as ratios within one run.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "app/frame_terrain.hpp"
#include "core/memory.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/packet_cast.hpp"
#include "raycast/raycast.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"
#include "scene/terrain_levels.hpp"
#include "view/view.hpp"

namespace {

using namespace aeoss;

struct PathFixture {
  FlightPath path;
  Environment env;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<PacketCaster> plain;
  /// With terrain levels: the first, middle and last frames' environments, and the
  /// casters on them.
  std::map<int, std::unique_ptr<FrameEnvironment>> frames;
  std::map<int, std::unique_ptr<PacketCaster>> frame_plain;
};

PathFixture& fixture(const std::string& name) {
  static std::map<std::string, std::unique_ptr<PathFixture>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<PathFixture>();
    slot->path = read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) / "flightpaths" /
                                  (name + ".toml"));
    slot->env = compile_scene(slot->path.scene);
  }
  return *slot;
}

int frame_of(const PathFixture& f, int which) {
  return which == 0 ? 1 : which == 1 ? (f.path.frame_count + 1) / 2 : f.path.frame_count;
}

/// The environment frame `which` is drawn from: the scene's, or with terrain levels the
/// frame's own (app/frame_terrain.hpp).
const Environment& env_of(PathFixture& f, int which, const Camera& camera) {
  if (!f.env.levels) return f.env;
  auto& slot = f.frames[which];
  if (!slot) slot = std::make_unique<FrameEnvironment>(f.env);
  return slot->at(camera);
}

void frames23(benchmark::State& state, const std::string& name, bool antialias, bool occlusion) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  PathFixture& f = fixture(name);
  const int which = static_cast<int>(state.range(0));
  const FrameSpec spec = frame_spec(f.path, f.env, frame_of(f, which));
  const Environment& env = env_of(f, which, spec.camera);
  const SceneTones tones = scene_tones(env, spec.conditions);
  ViewOptions options;
  for (auto _ : state) {
    const VisibleFrame v = render_visible(env, tones, spec.camera, options, antialias, occlusion);
    benchmark::DoNotOptimize(expand(v.vas, v.view, spec.camera, spec.conditions));
    state.counters["faces_drawn"] = v.view.stats.kept;
    state.counters["faces_occluded"] = v.view.stats.occluded;
    state.counters["spans"] = static_cast<double>(v.vas.spans.size());
    state.counters["units"] = static_cast<double>(v.view.units.size());
  }
}

/// The priority order alone: what ViewBuilder does before the first step is drawn.
void priority_order(benchmark::State& state, const std::string& name) {
  PathFixture& f = fixture(name);
  const int which = static_cast<int>(state.range(0));
  const FrameSpec spec = frame_spec(f.path, f.env, frame_of(f, which));
  const Environment& env = env_of(f, which, spec.camera);
  const SceneTones tones = scene_tones(env, spec.conditions);
  for (auto _ : state) {
    ViewBuilder builder(env, tones, spec.camera, ViewOptions{});
    benchmark::DoNotOptimize(&builder);
  }
}

void embree(benchmark::State& state, const std::string& name) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  PathFixture& f = fixture(name);
  const int which = static_cast<int>(state.range(0));
  const FrameSpec spec = frame_spec(f.path, f.env, frame_of(f, which));
  env_of(f, which, spec.camera);
  if (!f.caster) f.caster = std::make_unique<RayCaster>(f.env);
  const RayCaster& caster = f.env.levels ? f.frames[which]->caster(*f.caster) : *f.caster;
  for (auto _ : state) benchmark::DoNotOptimize(caster.cast(spec.camera));
}

void embree_plain(benchmark::State& state, const std::string& name) {
  PathFixture& f = fixture(name);
  const int which = static_cast<int>(state.range(0));
  const FrameSpec spec = frame_spec(f.path, f.env, frame_of(f, which));
  const Environment& env = env_of(f, which, spec.camera);
  std::unique_ptr<PacketCaster>& plain = env.levels ? f.frame_plain[which] : f.plain;
  if (!plain) plain = std::make_unique<PacketCaster>(env);
  FaceIdImage face;
  DepthImage depth;
  for (auto _ : state) {
    plain->cast(spec.camera, face, depth);
    benchmark::DoNotOptimize(face.pixels.data());
  }
}

/// A frame's terrain with levels: the selection and the rebuild of the terrain's faces,
/// objects and clusters, from any previous state (what a frame costs before Frame 2).
void frame_terrain(benchmark::State& state, const std::string& name) {
  PathFixture& f = fixture(name);
  const int which = static_cast<int>(state.range(0));
  const FrameSpec spec = frame_spec(f.path, f.env, frame_of(f, which));
  Environment env = f.env;
  for (auto _ : state) {
    const TerrainSelection blocks = select_terrain_blocks(env, spec.camera);
    replace_terrain_faces(env, blocks);
    benchmark::DoNotOptimize(env.faces.data());
  }
  state.counters["terrain_faces"] = static_cast<double>(env.faces.size() - env.levels->first_face);
  state.counters["tiles"] = env.levels->tiles();
}

void register_all() {
  for (const std::string name : {"valley-wide-low-pass"})
    for (int which = 0; which < 3; ++which)
      benchmark::RegisterBenchmark(("BM_frame_terrain/" + name + "/" +
                                    std::string(which == 0   ? "first"
                                                : which == 1 ? "middle"
                                                             : "last"))
                                       .c_str(),
                                   frame_terrain, name)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
  for (const std::string name :
       {"missile-complex-fly-in", "city-block-approach", "ridge-crest", "valley-wide-low-pass"}) {
    for (int which = 0; which < 3; ++which) {
      const std::string at = "/" + name + "/" +
                             std::string(which == 0   ? "first"
                                         : which == 1 ? "middle"
                                                      : "last");
      benchmark::RegisterBenchmark(("BM_frames23" + at).c_str(), frames23, name, true, true)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_frames23_point" + at).c_str(), frames23, name, false, true)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_frames23_no_occlusion" + at).c_str(), frames23, name, true,
                                   false)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_priority_order" + at).c_str(), priority_order, name)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_embree_1thread" + at).c_str(), embree, name)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_embree_plain" + at).c_str(), embree_plain, name)
          ->Arg(which)
          ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  aeoss::keep_freed_frame_buffers();  // as the aeoss command does
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
