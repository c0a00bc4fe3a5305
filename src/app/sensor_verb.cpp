#include "app/sensor_verb.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <map>

#include "app/batch.hpp"
#include "flight/flight_path.hpp"
#include "app/pipeline.hpp"
#include "output/output.hpp"
#include "output/tape.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

void setup_sensor(CLI::App& app, SensorOptions& o) {
  auto* cmd =
      app.add_subcommand("sensor", "re-run Frame 4 only, on a tape, with other sensor settings");
  cmd->add_option("tape", o.tape, "tape folder (OUT/<sequence>/tape, or OUT/<sequence>)")
      ->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--name", o.name,
                  "sequence name to write (default: <sequence>-<preset> or <sequence>-sensor)");
  cmd->add_option("--frames", o.frames,
                  "frames: 1-100, 1-100x5, 7,9,20-30 (default: every frame on the tape)");
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--preset", o.preset,
                  "sensor preset replacing the recorded settings: visual, flir, llltv");
  cmd->add_option("--set", o.sets, "sensor setting key=value (any [sensor] key; repeatable)");
  cmd->add_option("--format", o.format, "frame format: png, png16, tiff, exr (default: png)");
  cmd->add_flag("--resume", o.resume, "skip frames already written and valid");
  cmd->add_flag("--quiet", o.quiet, "print nothing but errors");
}

SensorSummary run_sensor(const SensorOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  const std::optional<ImageFormat> format = parse_image_format(o.format);
  if (!format)
    throw UsageError("--format: \"" + o.format + "\" is not one of png, png16, tiff, exr");
  const SensorChoice choice(o.preset, o.sets);

  // The tape's frames, by number, from their headers.
  std::filesystem::path dir = o.tape;
  if (std::filesystem::is_directory(dir / "tape")) dir /= "tape";
  if (!std::filesystem::is_directory(dir))
    throw InputError({o.tape.string()}, "", "no such tape folder");
  std::map<int, std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (const auto f = frame_number_of(e.path().filename().string(), ".exr"))
      files.emplace(*f, e.path());
  if (files.empty())
    throw InputError({dir.string()}, "", "no tape frames (frame_NNNN.exr) in this folder");
  const TapeFrame first = read_tape_frame(files.begin()->second, false);
  const TapeSequence sequence = first.sequence;

  std::vector<int> selected;
  if (o.frames == "all") {
    for (const auto& [f, p] : files) selected.push_back(f);
  } else {
    selected = select_frames(o.frames, sequence.frame_count);
    for (int f : selected)
      if (!files.count(f))
        throw InputError({"--frames"}, o.frames,
                         fmt::format("frame {} is not on the tape {}", f, dir.string()));
  }
  std::vector<FrameSpec> specs;
  for (int f : selected) {
    specs.push_back(read_tape_frame(files.at(f), false).spec);
    specs.back().sensor =
        choice.settings_for(specs.back().sensor, specs.back(), {files.at(f).string()});
  }
  for (int f : auto_gain_frames(specs))
    if (!files.count(f))
      throw InputError({dir.string()}, "auto_gain",
                       fmt::format("automatic gain needs frame {} on the tape", f));

  if (o.name)
    if (const std::string problem = sequence_name_problem(*o.name); !problem.empty())
      throw UsageError("--name: " + problem);
  SensorSummary summary;
  summary.directory =
      o.out / o.name.value_or(sequence.name + "-" + (o.preset ? choice.preset->preset : "sensor"));
  const std::size_t n = specs.size();
  summary.files.resize(n);
  std::vector<nlohmann::json> records(n);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i) {
    summary.files[i] = frame_file_name(specs[i].frame, sequence.frame_count, *format);
    records[i] = frame_record(specs[i], summary.files[i]);
    if (!(o.resume && frame_is_valid(summary.directory / summary.files[i], specs[i].camera.width,
                                     specs[i].camera.height, frame_description(records[i]))))
      todo.push_back(i);
  }
  create_output_folder(summary.directory);
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);

  std::vector<FrameSpec> pending;
  for (std::size_t i : todo) pending.push_back(specs[i]);
  const std::vector<int> window_frames = auto_gain_frames(pending);
  std::vector<ToneHistogram> h(window_frames.size());
  tbb::parallel_for(std::size_t{0}, window_frames.size(), [&](std::size_t i) {
    h[i] = tone_histogram(read_tape_frame(files.at(window_frames[i])).tone);
  });
  std::map<int, ToneHistogram> histograms;
  for (std::size_t i = 0; i < window_frames.size(); ++i) histograms.emplace(window_frames[i], h[i]);

  Progress progress(todo.size(), o.quiet);
  tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t t) {
    const std::size_t i = todo[t];
    const FrameSpec& spec = specs[i];
    const TapeFrame frame = read_tape_frame(files.at(spec.frame));
    const auto t0 = std::chrono::steady_clock::now();
    SensorFrame sensor = sensor_frame(spec);
    sensor.auto_range = auto_gain_range(spec, histograms);
    const DisplayImage display = run_frame4(frame.tone, spec.sensor, sensor);
    const double sensor_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    write_frame(summary.directory / summary.files[i], display, *format,
                frame_description(records[i]));
    records[i]["timings_ms"] = {{"sensor", sensor_ms}};
    progress.frame_done();
  });
  progress.finish();

  std::map<int, nlohmann::json> fresh;
  for (std::size_t i : todo) {
    fresh.emplace(specs[i].frame, records[i]);
    summary.rendered.push_back(specs[i].frame);
  }
  write_manifest(summary.directory,
                 {{"sequence", summary.directory.filename().string()},
                  {"tape", dir.string()},
                  {"fps", sequence.fps}},
                 sequence.frame_count, *format, fresh);
  if (!o.quiet) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    fmt::print("sensor: {} frames from the tape in {:.1f} s: {}/{}\n", todo.size(), seconds,
               summary.directory.string(), frame_file_pattern(sequence.frame_count, *format));
  }
  return summary;
}

}  // namespace aeoss
