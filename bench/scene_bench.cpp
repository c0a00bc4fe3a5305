// The Object Compiler on the city-block scene (>= 50 000 faces on a terrain grid):
// compile time (target under 1 s) and the process's peak resident memory after
// compiling (target under 200 MiB), reported as the counter `peak_rss_MiB`.
// Named BM_compile/<scene>; there is no image size for this stage.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "scene/scene.hpp"

namespace {

using namespace aeoss;

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

void compile(benchmark::State& state, const char* scene) {
  const auto file = std::filesystem::path(AEOSS_SOURCE_DIR) / "terrain" / scene / "scene.toml";
  std::size_t faces = 0;
  for (auto _ : state) {
    const Environment env = compile_scene(file);
    faces = env.faces.size();
    benchmark::DoNotOptimize(faces);
  }
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK_CAPTURE(compile, city_block, "city-block")
    ->Name("BM_compile/city-block")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, missile_complex, "missile-complex")
    ->Name("BM_compile/missile-complex")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
