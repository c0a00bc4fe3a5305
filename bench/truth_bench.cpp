// The cost of ground truth: one frame of the default fly-in rendered and written as
// `aeoss render` does (Frames 1-4, the PNG display frame), against the same with
// `--truth` (the per-object coverage, the exact unoccluded areas, the masks, the truth
// EXR and JSON). Both in one run, on one thread, at frames 1, 121 and 240:
//   build/bench/truth_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// CPU times are the process's (every thread, user and system: the kernel's copy of the
// written bytes counts). BM_truth_cost alternates a plain and a --truth frame in each
// iteration and reports counters plain_ms, truth_ms (process CPU per frame), ratio =
// truth / plain and cost_pct = 100 (ratio − 1); with repetitions, read the median row.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "app/pipeline.hpp"
#include "app/truth_verb.hpp"
#include "core/memory.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "output/truth_image.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

struct Fixture {
  FlightPath path;
  Environment env;
  std::filesystem::path dir;
  std::unique_ptr<TruthWriter> truth;
  std::unique_ptr<ToneCache> cache;
  Fixture()
      : path(read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) /
                              "flightpaths/missile-complex-fly-in.toml")),
        env(compile_scene(path.scene)),
        // Per process: two runs at once (a test run beside a benchmark) share no folder.
        dir(std::filesystem::temp_directory_path() /
            ("aeoss-truth-bench-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(dir);
    truth = std::make_unique<TruthWriter>(env, dir, path.frame_count, default_truth_min_pixels);
    cache = std::make_unique<ToneCache>(env);
  }
  ~Fixture() { std::filesystem::remove_all(dir); }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void render(benchmark::State& state, bool with_truth) {
  Fixture& f = fixture();
  const FrameSpec spec = frame_spec(f.path, f.env, static_cast<int>(state.range(0)));
  const std::string file = frame_file_name(spec.frame, f.path.frame_count);
  for (auto _ : state) {
    std::vector<double> coverage;
    const RenderedFrame frame =
        render_frame(f.env, spec, *f.cache, false, std::nullopt, with_truth ? &coverage : nullptr);
    write_frame(f.dir / file, frame.display, ImageFormat::png8, "{}");
    if (with_truth)
      benchmark::DoNotOptimize(f.truth->write(f.env, spec, frame.tones, coverage, file));
  }
}

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

/// A plain frame, then the same frame with --truth, in every iteration: the ratio of
/// their CPU times within one run.
void cost(benchmark::State& state) {
  Fixture& f = fixture();
  const FrameSpec spec = frame_spec(f.path, f.env, static_cast<int>(state.range(0)));
  const std::string file = frame_file_name(spec.frame, f.path.frame_count);
  double plain = 0.0, truth = 0.0;
  for (auto _ : state) {
    for (const bool with_truth : {false, true}) {
      const double t0 = process_cpu_ms();
      std::vector<double> coverage;
      const RenderedFrame frame = render_frame(f.env, spec, *f.cache, false, std::nullopt,
                                               with_truth ? &coverage : nullptr);
      write_frame(f.dir / file, frame.display, ImageFormat::png8, "{}");
      if (with_truth)
        benchmark::DoNotOptimize(f.truth->write(f.env, spec, frame.tones, coverage, file));
      (with_truth ? truth : plain) += process_cpu_ms() - t0;
    }
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["plain_ms"] = plain / n;
  state.counters["truth_ms"] = truth / n;
  state.counters["ratio"] = truth / plain;
  state.counters["cost_pct"] = 100.0 * (truth / plain - 1.0);
}

/// The parts of --truth alone: 0 the figures (frame_truth), 1 the EXR (second argument:
/// the TruthCompression; counter `bytes`, the file's size), 2 the JSON record.
void part(benchmark::State& state, int which) {
  Fixture& f = fixture();
  const FrameSpec spec = frame_spec(f.path, f.env, static_cast<int>(state.range(0)));
  std::vector<double> coverage;
  const RenderedFrame frame = render_frame(f.env, spec, *f.cache, false, std::nullopt, &coverage);
  const TruthLegend& legend = f.truth->truth_legend();
  const FrameTruth truth =
      frame_truth(f.env, legend, spec.camera, frame.tones.face, frame.tones.depth, coverage, 4.0);
  const auto compression = static_cast<TruthCompression>(state.range(1));
  for (auto _ : state) {
    if (which == 0)
      benchmark::DoNotOptimize(frame_truth(f.env, legend, spec.camera, frame.tones.face,
                                           frame.tones.depth, coverage, 4.0));
    if (which == 1) write_truth_image(f.dir / "t.exr", truth.ids, frame.tones.depth, compression);
    if (which == 2)
      write_text_atomically(f.dir / "t.json",
                            frame_truth_text(spec, legend, truth, "t.exr", "f.png") + "\n");
  }
  if (which == 1)
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(f.dir / "t.exr"));
}

}  // namespace

BENCHMARK(cost)
    ->Name("BM_truth_cost/missile-complex/640x480")
    ->Arg(1)
    ->Arg(121)
    ->Arg(240)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(part, BM_truth_figures / missile - complex / 640x480, 0)
    ->Args({1, 0})
    ->Args({121, 0})
    ->Args({240, 0})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
// Second argument: none, rle, zips, zip, piz, runs (the table in docs/ground-truth.md).
BENCHMARK_CAPTURE(part, BM_truth_exr / missile - complex / 640x480, 1)
    ->ArgsProduct({{121}, {0, 1, 2, 3, 4, 5}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(part, BM_truth_json / missile - complex / 640x480, 2)
    ->Args({121, 0})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render, BM_render_write / missile - complex / 640x480, false)
    ->Arg(1)
    ->Arg(121)
    ->Arg(240)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(render, BM_render_write_truth / missile - complex / 640x480, true)
    ->Arg(1)
    ->Arg(121)
    ->Arg(240)
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  keep_freed_frame_buffers();  // as the aeoss command does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
