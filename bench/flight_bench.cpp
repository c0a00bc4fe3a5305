// The flight-path interpreter: 100 000 frames' specifications per iteration (the
// target is under a second), for the default fly-in (look-at point, three waypoints)
// and the oil-storage orbit (seventeen waypoints above terrain, a named look-at
// object, the sun's computed position every frame).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "flight/flight_path.hpp"
#include "scene/scene.hpp"

namespace {

using namespace aeoss;

constexpr int frames = 100000;

void interpret(benchmark::State& state, const char* name) {
  FlightPath path =
      read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) / "flightpaths" / name);
  const Environment env = compile_scene(path.scene);
  // The same flight, sampled 100 000 times.
  path.fps *= static_cast<double>(frames) / path.frame_count;
  path.frame_count = frames;
  for (auto _ : state) benchmark::DoNotOptimize(frame_specs(path, env));
  state.SetItemsProcessed(state.iterations() * frames);
}

void BM_flight_fly_in(benchmark::State& state) { interpret(state, "missile-complex-fly-in.toml"); }
void BM_flight_orbit(benchmark::State& state) { interpret(state, "oil-storage-orbit-dusk.toml"); }

}  // namespace

BENCHMARK(BM_flight_fly_in)
    ->Name("BM_flight/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_flight_orbit)->Name("BM_flight/oil-storage/640x480")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
