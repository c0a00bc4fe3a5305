// Per-stage timings of one frame of the default fly-in at 640x480, and the same
// frame's visibility through Embree (one ray per element), measured in one run so
// that they can be compared as ratios. The frame is the fly-in's middle frame.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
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
  const auto tones = face_tones(f.env, f.spec.conditions);
  for (auto _ : state) benchmark::DoNotOptimize(build_view(f.env, tones, f.spec.camera));
}

void BM_view_scan(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto tones = face_tones(f.env, f.spec.conditions);
  const Camera& c = f.spec.camera;
  for (auto _ : state) {
    const View view = build_view(f.env, tones, c);
    benchmark::DoNotOptimize(expand(assemble(view, c.width, c.height), view, c, f.spec.conditions));
  }
}

void BM_sensor(benchmark::State& state) {
  const Fixture& f = fixture();
  const Camera& c = f.spec.camera;
  const View view = build_view(f.env, face_tones(f.env, f.spec.conditions), c);
  const ToneFrame frame = expand(assemble(view, c.width, c.height), view, c, f.spec.conditions);
  for (auto _ : state)
    benchmark::DoNotOptimize(run_frame4(frame.tone, f.spec.sensor, sensor_frame(f.spec)));
}

void BM_embree(benchmark::State& state) {
  const Fixture& f = fixture();
  const RayCaster caster(f.env);
  for (auto _ : state) benchmark::DoNotOptimize(caster.cast(f.spec.camera));
}

}  // namespace

BENCHMARK(BM_illuminate)->Name("BM_illuminate/missile-complex/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view)->Name("BM_view/missile-complex/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view_scan)->Name("BM_view_scan/missile-complex/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sensor)->Name("BM_sensor/missile-complex/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_embree)->Name("BM_embree/missile-complex/640x480")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
