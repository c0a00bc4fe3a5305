#include "app/sensor_verb.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <map>

#include "app/batch.hpp"
#include "app/pipeline.hpp"
#include "core/stopwatch.hpp"
#include "flight/flight_path.hpp"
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
  add_threads_option(*cmd, o.threads);
  add_sensor_options(*cmd, o.preset, o.sets, "the recorded settings");
  cmd->add_option("--format", o.format,
                  "frame format: " + known_names<ImageFormat>() + " (default: png)");
  cmd->add_flag("--resume", o.resume, "skip frames already written and valid");
  add_quiet_flag(*cmd, o.quiet);
}

namespace {

/// The tape's frame files by frame number; `dir` becomes the tape folder itself.
std::map<int, std::filesystem::path> tape_files(const std::filesystem::path& given,
                                                std::filesystem::path& dir) {
  dir = given;
  if (std::filesystem::is_directory(dir / "tape")) dir /= "tape";
  if (!std::filesystem::is_directory(dir))
    throw InputError({given.string()}, "", "no such tape folder");
  std::map<int, std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (const auto f = frame_number_of(e.path().filename().string(), ".exr"))
      files.emplace(*f, e.path());
  if (files.empty())
    throw InputError({dir.string()}, "", "no tape frames (frame_NNNN.exr) in this folder");
  return files;
}

/// `--frames` among the frames on the tape (`all`: every one of them).
std::vector<int> tape_frames(const std::string& frames, int frame_count,
                             const std::map<int, std::filesystem::path>& files,
                             const std::filesystem::path& dir) {
  std::vector<int> selected;
  if (frames == "all") {
    for (const auto& [f, p] : files) selected.push_back(f);
    return selected;
  }
  selected = select_frames(frames, frame_count);
  for (int f : selected)
    if (!files.count(f))
      throw InputError({"--frames"}, frames,
                       fmt::format("frame {} is not on the tape {}", f, dir.string()));
  return selected;
}

}  // namespace

SensorSummary run_sensor(const SensorOptions& o) {
  const auto started = steady_clock::now();
  const ImageFormat format = image_format_option(o.format);
  const SensorChoice choice(o.preset, o.sets);
  std::filesystem::path dir;
  const std::map<int, std::filesystem::path> files = tape_files(o.tape, dir);
  const TapeSequence sequence = read_tape_frame(files.begin()->second, false).sequence;
  std::vector<FrameSpec> specs;
  for (int f : tape_frames(o.frames, sequence.frame_count, files, dir)) {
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

  const std::string name =
      o.name.value_or(sequence.name + "-" + (o.preset ? choice.preset->preset : "sensor"));
  FrameBatch batch({o.out / name, sequence.frame_count, format, o.threads, o.resume, o.quiet, {}},
                   std::move(specs));
  batch.skip_done();
  batch.create_folders();
  const std::map<int, ToneHistogram> histograms = batch.auto_gain_histograms(
      [&](int f) { return tone_histogram(read_tape_frame(files.at(f)).tone); });
  batch.run([&](std::size_t i, const FrameSpec& spec, nlohmann::json& record) {
    const TapeFrame frame = read_tape_frame(files.at(spec.frame));
    const auto t0 = steady_clock::now();
    SensorFrame sensor = sensor_frame(spec);
    sensor.auto_range = auto_gain_range(spec, histograms);
    const DisplayImage display = run_frame4(frame.tone, spec.sensor, sensor);
    const double sensor_ms = ms_since(t0);
    write_frame(batch.directory() / batch.file(i), display, format, frame_description(record));
    record["timings_ms"] = {{"sensor", sensor_ms}};
  });
  batch.write_manifest({{"sequence", batch.directory().filename().string()},
                        {"tape", dir.string()},
                        {"fps", sequence.fps}});
  batch.end();
  if (!o.quiet)
    fmt::print("sensor: {} frames from the tape in {:.1f} s: {}/{}\n", batch.todo().size(),
               seconds_since(started), batch.directory().string(),
               frame_file_pattern(sequence.frame_count, format));
  return {batch.directory(), batch.files(), batch.completed()};
}

}  // namespace aeoss
