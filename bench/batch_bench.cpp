// Batch runs at scale: the manifest of 100 000 frames, a one-day 1 Hz KML log, a scene
// of 100 000 objects, PNG encoding per zlib level, and frames per second end to end.
//   build/bench/batch_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Targets (issue 16): manifest < 1 s, KML < 2 s, compile < 5 s, >= 200 frames/s end to end.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/batch.hpp"
#include "app/pipeline.hpp"
#include "app/render.hpp"
#include "core/memory.hpp"
#include "core/toml_reader.hpp"
#include "flight/flight_path.hpp"
#include "flight/solar_position.hpp"
#include "flight/track.hpp"
#include "output/output.hpp"
#include "output/png.hpp"
#include "scene/scene.hpp"
#include "sensor/sensor.hpp"

using namespace aeoss;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / fmt::format("aeoss-bench-{}-{}", getpid(), name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

const std::filesystem::path source = AEOSS_SOURCE_DIR;

void BM_manifest(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const FlightPath path = read_flight_path(source / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const FrameSpec spec = frame_spec(path, env, 1);
  std::map<int, nlohmann::json> fresh;
  for (int f = 1; f <= n; ++f) {
    FrameSpec s = spec;
    s.frame = f;
    auto record = frame_record(s, frame_file_name(f, n));
    record["timings_ms"] = {{"scan", 1.0}, {"write", 2.0}};
    fresh.emplace(f, std::move(record));
  }
  const auto dir = scratch("manifest");
  for (auto _ : state) write_manifest(dir, {{"sequence", "bench"}}, n, ImageFormat::png8, fresh);
  state.counters["MiB"] =
      static_cast<double>(std::filesystem::file_size(dir / "manifest.json")) / 1048576.0;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_manifest)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

/// `--frames 1-2` of a 1e8-frame sequence: the listing finds two files.
void BM_manifest_two_of_1e8(benchmark::State& state) {
  const FlightPath path = read_flight_path(source / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  std::map<int, nlohmann::json> fresh;
  for (int f = 1; f <= 2; ++f) fresh.emplace(f, frame_record(frame_spec(path, env, f), "x"));
  const auto dir = scratch("manifest-1e8");
  for (auto _ : state)
    write_manifest(dir, {{"sequence", "bench"}}, 100000000, ImageFormat::png8, fresh);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_manifest_two_of_1e8)->Unit(benchmark::kMillisecond);

void BM_kml_read(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<TrackPoint> points;
  for (int i = 0; i < n; ++i)
    points.push_back(
        {static_cast<double>(i), {30.0 + i * 1e-6, -86.5, 1000.0}, {10.0, -5.0, 0.0}, {}});
  const auto dir = scratch("kml");
  std::ofstream(dir / "day.kml") << track_kml("day", points, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(read_kml_track(dir / "day.kml"));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_kml_read)->Arg(86400)->Unit(benchmark::kMillisecond)->Iterations(1);

std::string many_objects(int n) {
  std::string text =
      "[scene]\nname = \"many\"\norigin = { lat = 30.47, lon = -86.53, height = 20.0 }\n"
      "[terrain]\nsize = { east = 30000.0, north = 30000.0 }\n"
      "tones = { day_bright = 110, day_dark = 90, night_bright = 70, night_dark = 60 }\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i)
    text += fmt::format(
        "[[object]]\nmodel = \"box_building\"\nname = \"b{}\"\nat = {{ east = {}, north = {} }}\n"
        "size = {{ length = 10.0, width = 8.0, height = 6.0 }}\n"
        "tones.roof = {{ day_bright = 200, day_dark = 120, night_bright = 60, night_dark = 50 }}\n"
        "tones.walls = {{ day_bright = 170, day_dark = 110, night_bright = 120, night_dark = 110 "
        "}}\n",
        i, (i % side) * 25.0 - side * 12.5, (i / side) * 25.0 - side * 12.5);
  return text;
}

/// Parsing, compiling and freeing a scene of n box buildings (as `aeoss compile` does,
/// with its allocator settings).
void BM_compile_objects(benchmark::State& state) {
  keep_freed_frame_buffers();
  const std::string text = many_objects(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(compile_scene(read_toml_text(text, "many.toml")));
}
BENCHMARK(BM_compile_objects)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The parts of it: parsing alone (toml++ builds and frees the document).
void BM_parse_objects(benchmark::State& state) {
  keep_freed_frame_buffers();
  const std::string text = many_objects(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(read_toml_text(text, "many.toml"));
}
BENCHMARK(BM_parse_objects)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

/// PNG encoding of the fly-in's first FLIR frame (640×480) per zlib level, filters on
/// and off, and zlib strategy (-1: libspng's default); visual:1 the same frame through
/// the noiseless `visual` preset. Counter `bytes` is the file size.
DisplayImage fly_in_frame(const char* preset) {
  const FlightPath path = read_flight_path(source / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  FrameSpec spec = frame_spec(path, env, 1);
  if (!sensor_preset(preset, spec.sensor)) throw std::runtime_error("no such preset");
  return render_frame(env, spec).display;
}

void BM_png_level(benchmark::State& state) {
  static const DisplayImage flir = fly_in_frame("flir");
  static const DisplayImage visual = fly_in_frame("visual");
  const DisplayImage& display = state.range(3) == 0 ? flir : visual;
  std::vector<std::uint8_t> u8(display.levels.size());
  for (std::size_t i = 0; i < u8.size(); ++i) u8[i] = display.display8(i);
  const PngSettings settings{static_cast<int>(state.range(0)), state.range(1) != 0,
                             static_cast<int>(state.range(2))};
  std::size_t bytes = 0;
  for (auto _ : state)
    bytes =
        encode_png(u8.data(), display.levels.width, display.levels.height, "{}", settings).size();
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_png_level)
    ->ArgsProduct({{0, 1, 2, 3, 6, 9}, {0, 1}, {-1}, {0, 1}})
    ->ArgsProduct({{1, 6}, {0, 1}, {2, 3}, {0, 1}})  // zlib strategies: 2 Huffman only, 3 RLE
    ->ArgNames({"level", "filters", "strategy", "visual"})
    ->Unit(benchmark::kMillisecond);

/// `aeoss render` of the fly-in's first 120 frames (640×480, FLIR) on 2 threads, reading,
/// compiling, rendering, writing and the manifest, with the allocator settings of
/// `aeoss` (core/memory.hpp): counter `frames_per_s`.
void BM_render_end_to_end(benchmark::State& state) {
  keep_freed_frame_buffers();  // as aeoss's main does
  const auto dir = scratch("render");
  RenderOptions o;
  o.flightpath = source / "flightpaths/missile-complex-fly-in.toml";
  o.out = dir;
  o.frames = "1-120";
  o.threads = 2;
  o.quiet = true;
  for (auto _ : state) {
    run_render(o);
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      120.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_render_end_to_end)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
