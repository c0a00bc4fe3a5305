// Frame 4 against OpenCV's filter2D alone on the same kernel, and frames written per
// second per format, on the default fly-in's middle frame at 640x480, in one run.
// The target: the whole of Frame 4 with the seed's FLIR settings (its 5x5 weights, 25 %
// noise, the eight-detector pattern) within 1.5x of that one filter. Both run on one
// thread (cv::setNumThreads(1)): the renderer parallelizes over frames, not within one.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "app/pipeline.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "scene/scene.hpp"
#include "sensor/noise.hpp"
#include "sensor/sensor.hpp"

namespace {

using namespace aeoss;

struct Fixture {
  FrameSpec spec;
  RenderedFrame frame;
  Fixture() {
    const FlightPath path = read_flight_path(std::filesystem::path(AEOSS_SOURCE_DIR) /
                                             "flightpaths/missile-complex-fly-in.toml");
    const Environment env = compile_scene(path.scene);
    spec = frame_spec(path, env, (path.frame_count + 1) / 2);
    sensor_preset("flir", spec.sensor);  // the seed's figure 7, as it stands
    frame = render_frame(env, spec);
    cv::setNumThreads(1);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_sensor_frame4(benchmark::State& state) {
  const Fixture& f = fixture();
  const SensorFrame sf = sensor_frame(f.spec);
  for (auto _ : state) benchmark::DoNotOptimize(run_frame4(f.frame.tones.tone, f.spec.sensor, sf));
}

void BM_sensor_filter2d(benchmark::State& state) {
  const Fixture& f = fixture();
  const ToneImage& tone = f.frame.tones.tone;
  const cv::Mat src(tone.height, tone.width, CV_32F, const_cast<float*>(tone.pixels.data()));
  const Kernel k = make_kernel(f.spec.sensor.transfer, sensor_frame(f.spec).element);
  const cv::Mat kernel(k.height, k.width, CV_32F, const_cast<float*>(k.weights.data()));
  cv::Mat dst;
  for (auto _ : state) {
    cv::filter2D(src, dst, CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(dst.data);
  }
}

void BM_sensor_transfer(benchmark::State& state) {
  const Fixture& f = fixture();
  const Kernel k = make_kernel(f.spec.sensor.transfer, sensor_frame(f.spec).element);
  for (auto _ : state) benchmark::DoNotOptimize(convolve(f.frame.tones.tone, k));
}

void BM_sensor_noise(benchmark::State& state) {
  const Fixture& f = fixture();
  const ToneImage& tone = f.frame.tones.tone;
  std::vector<float> line(static_cast<std::size_t>(tone.width));
  for (auto _ : state)
    for (int y = 0; y < tone.height; ++y) {
      unit_noise(f.spec.seed, f.spec.frame, tone.index(0, y), tone.width, NoiseShape::gaussian,
                 line.data());
      benchmark::DoNotOptimize(line.data());
    }
}

void BM_output_write(benchmark::State& state, ImageFormat format) {
  const Fixture& f = fixture();
  const auto dir =
      std::filesystem::temp_directory_path() / ("aeoss-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / frame_file_name(1, 1, format);
  const std::string description = frame_record(f.spec, file.filename().string()).dump();
  for (auto _ : state) write_frame(file, f.frame.display, format, description);
  state.SetItemsProcessed(
      state.iterations());  // frames per second, wall clock (encoders may use threads)
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_sensor_frame4)
    ->Name("BM_sensor/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sensor_filter2d)
    ->Name("BM_sensor_filter2d/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sensor_transfer)
    ->Name("BM_sensor_transfer/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sensor_noise)
    ->Name("BM_sensor_noise/missile-complex/640x480")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_output_write, png, ImageFormat::png8)
    ->Name("BM_output_png/missile-complex/640x480")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_output_write, png16, ImageFormat::png16)
    ->Name("BM_output_png16/missile-complex/640x480")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_output_write, tiff, ImageFormat::tiff)
    ->Name("BM_output_tiff/missile-complex/640x480")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_output_write, exr, ImageFormat::exr)
    ->Name("BM_output_exr/missile-complex/640x480")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
