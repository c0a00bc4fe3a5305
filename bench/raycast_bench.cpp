// Embree primary visibility on the default fly-in's middle frame at 640×480 and
// 1920×1080: coherent packets of 8 against single rays, all cores and one thread, the
// supersampled reference (4×4 rays per element), and the cross-check's overhead on a
// render (the whole frame pipeline alone, and with the Embree cast and the comparison),
// measured in one run so that they compare as ratios. At 1920×1080 the horizontal
// field of view widens to keep the elements square.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/pipeline.hpp"
#include "flight/flight_path.hpp"
#include "raycast/raycast.hpp"
#include "raycast/visibility_compare.hpp"
#include "scene/scene.hpp"

namespace {

using namespace aeoss;

struct Fixture {
  Environment env;
  FrameSpec spec;
  std::unique_ptr<RayCaster> caster;
  Fixture() {
    const FlightPath path = read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) /
                                             "flightpaths/missile-complex-fly-in.toml");
    env = compile_scene(path.scene);
    spec = frame_spec(path, env, (path.frame_count + 1) / 2);
    caster = std::make_unique<RayCaster>(env);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

FrameSpec sized(int width, int height) {
  FrameSpec s = fixture().spec;
  s.camera.tan_half_h = s.camera.tan_half_v * width / height;
  s.camera.width = width;
  s.camera.height = height;
  return s;
}

/// `threads` 0: all cores.
std::optional<tbb::global_control> limit_threads(int threads) {
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  return limit;
}

void embree(benchmark::State& state, int width, int height, RayMode mode, int threads) {
  const Camera c = sized(width, height).camera;
  const auto limit = limit_threads(threads);
  for (auto _ : state) benchmark::DoNotOptimize(fixture().caster->cast(c, mode));
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(width) * height,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

void embree_supersampled(benchmark::State& state, int width, int height, int n) {
  const Camera c = sized(width, height).camera;
  for (auto _ : state) benchmark::DoNotOptimize(fixture().caster->cast_supersampled(c, n));
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(width) * height * n * n,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

void render(benchmark::State& state, int width, int height, bool crosscheck) {
  const Fixture& f = fixture();
  const FrameSpec spec = sized(width, height);
  for (auto _ : state) {
    const RenderedFrame frame = render_frame(f.env, spec);
    if (crosscheck) {
      const Visibility seen = f.caster->cast(spec.camera);
      benchmark::DoNotOptimize(
          compare_visibility(f.env, frame.tones.face, frame.tones.depth, seen));
    }
    benchmark::DoNotOptimize(frame);
  }
}

void compare(benchmark::State& state, int width, int height) {
  const Fixture& f = fixture();
  const FrameSpec spec = sized(width, height);
  const RenderedFrame frame = render_frame(f.env, spec);
  const Visibility seen = f.caster->cast(spec.camera);
  for (auto _ : state)
    benchmark::DoNotOptimize(compare_visibility(f.env, frame.tones.face, frame.tones.depth, seen));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scene = "missile-complex";
  for (auto [w, h] : {std::pair{640, 480}, std::pair{1920, 1080}}) {
    const std::string size = "/" + scene + "/" + std::to_string(w) + "x" + std::to_string(h);
    auto reg = [](const std::string& name, auto fn) {
      benchmark::RegisterBenchmark(name.c_str(), fn)->Unit(benchmark::kMillisecond)->UseRealTime();
    };
    const int width = w, height = h;
    reg("BM_embree" + size,
        [=](benchmark::State& s) { embree(s, width, height, RayMode::packets, 0); });
    reg("BM_embree_single" + size,
        [=](benchmark::State& s) { embree(s, width, height, RayMode::single, 0); });
    reg("BM_embree_1thread" + size,
        [=](benchmark::State& s) { embree(s, width, height, RayMode::packets, 1); });
    reg("BM_embree_single_1thread" + size,
        [=](benchmark::State& s) { embree(s, width, height, RayMode::single, 1); });
    reg("BM_embree_4x4" + size,
        [=](benchmark::State& s) { embree_supersampled(s, width, height, 4); });
    reg("BM_render" + size, [=](benchmark::State& s) { render(s, width, height, false); });
    reg("BM_render_crosscheck" + size,
        [=](benchmark::State& s) { render(s, width, height, true); });
    reg("BM_compare" + size, [=](benchmark::State& s) { compare(s, width, height); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
