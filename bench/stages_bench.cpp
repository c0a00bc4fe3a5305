// Per-stage timings of one frame of the default fly-in at 640x480, measured in one
// run so that they can be compared as ratios. The frame is the fly-in's middle frame.
// (Embree's visibility of the same frame: BM_embree_1thread, the cross-check's caster on
// one thread, and BM_embree_plain, plain Embree on one thread, below; more in
// raycast_bench.cpp.)
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <optional>

#include "core/memory.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/packet_cast.hpp"
#include "raycast/raycast.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"
#include "sensor/sensor.hpp"
#include "view/view.hpp"

namespace {

using namespace aeoss;

struct Fixture {
  FlightPath path;
  Environment env;
  FrameSpec spec;
  Fixture() {
    path = read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) /
                            "flightpaths/missile-complex-fly-in.toml");
    env = compile_scene(path.scene);
    spec = frame_spec(path, env, (path.frame_count + 1) / 2);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_illuminate(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(face_tones(f.env, f.spec.conditions));
}

void BM_view(benchmark::State& state) {
  const Fixture& f = fixture();
  const SceneTones tones = scene_tones(f.env, f.spec.conditions);
  for (auto _ : state) benchmark::DoNotOptimize(build_view(f.env, tones, f.spec.camera));
}

/// Frames 2 + 3 of one frame, timed.
void time_view_scan(benchmark::State& state, const Environment& env, const Camera& camera,
                    const Conditions& conditions, bool antialias) {
  const SceneTones tones = scene_tones(env, conditions);
  for (auto _ : state) {
    const View view = build_view(env, tones, camera);
    benchmark::DoNotOptimize(expand(assemble(view, camera, antialias), view, camera, conditions));
  }
}

/// Frames 2 + 3 at a resolution (the fly-in's field of view), anti-aliased or point sampled.
void view_scan(benchmark::State& state, int width, int height, bool antialias) {
  const Fixture& f = fixture();
  Camera c = f.spec.camera;
  c.width = width;
  c.height = height;
  time_view_scan(state, f.env, c, f.spec.conditions, antialias);
}

/// Frames 2 + 3, anti-aliased at 640×480, on frame `state.range(0)` of the fly-in: how the
/// time varies along it (the first frames see the whole complex, the last few buildings).
void BM_view_scan_frame(benchmark::State& state) {
  const Fixture& f = fixture();
  const FrameSpec spec = frame_spec(f.path, f.env, static_cast<int>(state.range(0)));
  time_view_scan(state, f.env, spec.camera, spec.conditions, true);
}

void BM_sensor(benchmark::State& state) {
  const Fixture& f = fixture();
  const Camera& c = f.spec.camera;
  const View view = build_view(f.env, scene_tones(f.env, f.spec.conditions), c);
  const ToneFrame frame = expand(assemble(view, c, true), view, c, f.spec.conditions);
  for (auto _ : state)
    benchmark::DoNotOptimize(run_frame4(frame.tone, f.spec.sensor, sensor_frame(f.spec)));
}

}  // namespace

BENCHMARK(BM_illuminate)
    ->Name("BM_illuminate/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view)->Name("BM_view/missile-complex/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(view_scan, aa_640, 640, 480, true)
    ->Name("BM_view_scan/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(view_scan, aa_1920, 1920, 1080, true)
    ->Name("BM_view_scan/missile-complex/1920x1080")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(view_scan, point_640, 640, 480, false)
    ->Name("BM_view_scan_point/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(view_scan, point_1920, 1920, 1080, false)
    ->Name("BM_view_scan_point/missile-complex/1920x1080")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view_scan_frame)
    ->Name("BM_view_scan_frame/missile-complex/640x480")
    ->Arg(1)
    ->Arg(60)
    ->Arg(180)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sensor)->Name("BM_sensor/missile-complex/640x480")->Unit(benchmark::kMillisecond);

/// The same frame's visibility through Embree, one ray per element centre, packets on
/// one thread: the reference the scan-line renderer's speed is compared with in this run.
void embree_1thread(benchmark::State& state, int width, int height) {
  const Fixture& f = fixture();
  const RayCaster caster(f.env);
  Camera c = f.spec.camera;
  c.width = width;
  c.height = height;
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) benchmark::DoNotOptimize(caster.cast(c, RayMode::packets));
}

BENCHMARK_CAPTURE(embree_1thread, 640, 640, 480)
    ->Name("BM_embree_1thread/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(embree_1thread, 1920, 1920, 1080)
    ->Name("BM_embree_1thread/missile-complex/1920x1080")
    ->Unit(benchmark::kMillisecond);

/// The same visibility through plain Embree (raycast/packet_cast.hpp): one thread, default
/// scene flags, rtcIntersect16 packets over 4×4 elements, no intersection filter.
void embree_plain(benchmark::State& state, int width, int height) {
  const Fixture& f = fixture();
  const PacketCaster caster(f.env);
  Camera c = f.spec.camera;
  c.width = width;
  c.height = height;
  FaceIdImage face;
  DepthImage depth;
  for (auto _ : state) {
    caster.cast(c, face, depth);
    benchmark::DoNotOptimize(face.pixels.data());
    benchmark::DoNotOptimize(depth.pixels.data());
  }
}

BENCHMARK_CAPTURE(embree_plain, 640, 640, 480)
    ->Name("BM_embree_plain/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(embree_plain, 1920, 1920, 1080)
    ->Name("BM_embree_plain/missile-complex/1920x1080")
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  aeoss::keep_freed_frame_buffers();  // as the aeoss command does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
