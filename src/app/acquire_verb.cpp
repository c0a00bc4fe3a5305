#include "app/acquire_verb.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "analysis/mtf.hpp"
#include "app/batch.hpp"
#include "app/frame_terrain.hpp"
#include "app/pipeline.hpp"
#include "app/truth_verb.hpp"
#include "flight/flight_path.hpp"
#include "output/atomic_file.hpp"
#include "output/output.hpp"
#include "scene/scene.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

namespace {

/// The chart: probabilities against frame (with range along the top) and against range.
constexpr const char* chart_script = R"PY(
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
data = json.load(open(sys.argv[1]))
targets = data["targets"]
fig, axes = plt.subplots(len(targets), 2, figsize=(12, 4.2 * len(targets)), squeeze=False)
names = ["detection", "recognition", "identification"]
colours = ["tab:green", "tab:orange", "tab:red"]
for row, t in enumerate(targets):
    frames = [s["frame"] for s in t["frames"]]
    ranges = [s["range"] for s in t["frames"]]
    for k, name in enumerate(names):
        p = [s["p_" + name] for s in t["frames"]]
        axes[row][0].plot(frames, p, color=colours[k], label=name)
        axes[row][1].plot(ranges, p, color=colours[k], label=name)
        first = t["first_at_50"][name]
        if first is not None:
            axes[row][0].axvline(first["frame"], color=colours[k], ls="--", lw=0.8)
            axes[row][0].annotate("frame %d\n%.0f m" % (first["frame"], first["range"]),
                                  (first["frame"], 0.5), textcoords="offset points",
                                  xytext=(4, -28 - 22 * k), fontsize=8, color=colours[k])
            axes[row][1].axvline(first["range"], color=colours[k], ls="--", lw=0.8)
    for ax in axes[row]:
        ax.axhline(0.5, color="grey", lw=0.5)
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("probability")
        ax.grid(alpha=0.3)
    axes[row][0].set_xlabel("frame")
    axes[row][1].set_xlabel("slant range, m")
    axes[row][1].invert_xaxis()
    axes[row][0].set_title("%s: %s" % (t["name"], data["label"]))
    axes[row][1].set_title("%s against range" % t["name"])
    axes[row][0].legend(loc="upper left")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=100)
)PY";

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Runs the chart script; returns what went wrong, or an empty string.
std::string draw_chart(const std::filesystem::path& json, const std::filesystem::path& png) {
  const std::string python = "/usr/bin/python3";
  if (!std::filesystem::exists(python)) return python + " is missing";
  const std::string command =
      python + " - " + quoted(json.string()) + " " + quoted(png.string()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "w");
  if (!pipe) return "cannot run " + python;
  std::fputs(chart_script, pipe);
  const int status = pclose(pipe);
  if (status != 0) return "matplotlib could not draw it (is python3-matplotlib installed?)";
  return {};
}

}  // namespace

void setup_acquire(CLI::App& app, AcquireOptions& o) {
  auto* cmd = app.add_subcommand(
      "acquire", "detection, recognition and identification probabilities of [[target]]s");
  cmd->add_option("flightpath", o.flightpath, "flight-path file with [[target]] tables")
      ->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--name", o.name, "folder name under OUT (default: the sequence's name)");
  cmd->add_option("--frames", o.frames, "frames: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  add_threads_option(*cmd, o.threads);
  add_sensor_options(*cmd, o.preset, o.sets, "the flight path's");
  cmd->add_option("--resolution", o.resolution,
                  "WxH: the camera's resolution at the same field of view");
  cmd->add_option("--snr-threshold", o.snr_threshold,
                  "integrated SNR at which a bar shows (default 3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--eye-seconds", o.eye_seconds,
                  "the eye's integration time, seconds (default 0.1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("!--no-chart", o.chart, "do not draw acquire.png");
  add_quiet_flag(*cmd, o.quiet);
}

namespace {

/// `--resolution WxH`, or 0 × 0 without it.
std::pair<int, int> resolution_option(const std::optional<std::string>& text) {
  int width = 0, height = 0;
  if (text) {
    char x = 0;
    std::istringstream in(*text);
    if (!(in >> width >> x >> height) || x != 'x' || !in.eof() || width < 1 || height < 1 ||
        width > 100000 || height > 100000)
      throw UsageError("--resolution: \"" + *text + "\" is not WxH (e.g. 320x240)");
  }
  return {width, height};
}

/// The flight path's `[[target]]`s with the legend's ids of their objects.
std::vector<AcquireTarget> acquire_targets(const FlightPath& path, const TruthLegend& legend) {
  std::vector<AcquireTarget> targets;
  for (const Target& t : path.targets) {
    AcquireTarget a;
    a.name = t.name;
    a.critical_dimension = t.critical_dimension;
    a.n50[0] = t.n50_detection;
    a.n50[1] = t.n50_recognition;
    a.n50[2] = t.n50_identification;
    for (const LocatedString& name : t.objects)
      for (const TruthObject& obj : legend.objects)
        if (obj.name == name.value) a.ids.push_back(obj.id);
    targets.push_back(a);
  }
  return targets;
}

constexpr const char* tasks[3] = {"detection", "recognition", "identification"};

/// A target's entry of acquire.json, its rows of acquire.csv and its printed lines.
nlohmann::json target_report(const AcquireTarget& target, const std::vector<AcquireSample>& samples,
                             const TruthLegend& legend, std::ostringstream& csv,
                             std::vector<std::string>& lines) {
  nlohmann::json first = nlohmann::json::object(), frames = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) {
    const auto at = first_at_half(samples, k);
    first[tasks[k]] = at ? nlohmann::json{{"frame", samples[*at].frame},
                                          {"range", samples[*at].range},
                                          {"cycles", samples[*at].cycles}}
                         : nlohmann::json(nullptr);
    lines.push_back(at ? fmt::format("{}: {} >= 50 % from frame {} (range {:.0f} m)", target.name,
                                     tasks[k], samples[*at].frame, samples[*at].range)
                       : fmt::format("{}: {} >= 50 %: not reached in the {} frames", target.name,
                                     tasks[k], samples.size()));
  }
  for (const AcquireSample& s : samples) {
    frames.push_back(sample_json(s));
    csv << target.name << ',' << sample_csv_row(s) << '\n';
  }
  nlohmann::json names = nlohmann::json::array();
  for (std::uint32_t id : target.ids) names.push_back(legend.objects[id - 1].name);
  return {{"name", target.name},
          {"objects", names},
          {"critical_dimension", target.critical_dimension > 0.0
                                     ? nlohmann::json(target.critical_dimension)
                                     : nlohmann::json("sqrt(projected area)")},
          {"n50",
           {{"detection", target.n50[0]},
            {"recognition", target.n50[1]},
            {"identification", target.n50[2]}}},
          {"first_at_50", first},
          {"frames", frames}};
}

/// acquire.json around the targets' entries.
nlohmann::json acquire_json(const AcquireOptions& o, const FlightPath& path, const FrameSpec& s0,
                            const AcquireModel& model, nlohmann::json targets) {
  const std::string label =
      fmt::format("{} sensor, {}x{}", s0.sensor.preset.empty() ? "custom" : s0.sensor.preset,
                  s0.camera.width, s0.camera.height);
  return {{"sequence", path.name},
          {"flightpath", o.flightpath.string()},
          {"label", label},
          {"resolution", {s0.camera.width, s0.camera.height}},
          {"sensor", sensor_json(s0.sensor)},
          {"mtf", mtf_json(mtf_curve(make_kernel(s0.sensor.transfer, element_size(s0.camera)),
                                     element_size(s0.camera)))},
          {"model",
           {{"ttpf", "P = x^E / (1 + x^E), x = N / N50, E = 2.7 + 0.7 x"},
            {"cycles",
             "N = D * f_r; f_r: lowest f (<= 0.5 cycles/element) where C_fog*MTF(f) < "
             "floor or C_fog*MTF(f)*sqrt(n(f)*m)/sigma < k, n(f) = clamp(D/(2f), 1, D^2), "
             "m = max(1, fps*eye_seconds)"},
            {"snr_threshold", model.snr_threshold},
            {"eye_seconds", model.eye_seconds},
            {"frames_integrated", std::max(1.0, model.fps * model.eye_seconds)}}},
          {"targets", std::move(targets)}};
}

/// acquire.png from acquire.json; a problem is a warning, not a failure.
void write_chart(const std::filesystem::path& directory) {
  std::string why;
  try {
    // matplotlib draws into a hidden file beside the chart; its bytes then go to the
    // chart's name in one checked atomic write, and the hidden file is removed.
    const std::filesystem::path drawn = directory / ".acquire.chart.png";
    why = draw_chart(directory / "acquire.json", drawn);
    if (why.empty()) {
      std::ifstream in(drawn, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      if (!in.good() && !in.eof())
        why = "cannot read the drawn chart";
      else
        write_bytes_atomically(directory / "acquire.png", bytes.data(), bytes.size());
    }
    std::error_code ec;
    std::filesystem::remove(drawn, ec);
  } catch (const OutputError& e) {
    why = e.what();
  }
  if (!why.empty()) fmt::print(stderr, "aeoss: warning: no chart: {}\n", why);
}

}  // namespace

AcquireResult run_acquire(const AcquireOptions& o) {
  const SensorChoice choice(o.preset, o.sets);
  const auto [width, height] = resolution_option(o.resolution);
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_flight_scene(path);
  if (path.targets.empty())
    throw InputError({o.flightpath.string()}, "target",
                     "no [[target]] table: aeoss acquire needs at least one");
  check_targets(path, env);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  std::vector<FrameSpec> specs = frame_specs(path, env, selected);
  for (FrameSpec& spec : specs) {
    if (width > 0) {
      spec.camera.width = width;
      spec.camera.height = height;
    }
    spec.sensor = choice.settings_for(spec.sensor, spec, {o.flightpath.string()});
  }
  const TruthLegend legend = make_legend(env);
  const std::vector<AcquireTarget> targets = acquire_targets(path, legend);
  const AcquireModel model{o.snr_threshold, o.eye_seconds, path.fps};

  AcquireResult result;
  FrameBatch batch({o.out / (o.name ? *o.name : path.name),
                    path.frame_count,
                    ImageFormat::png8,
                    o.threads,
                    false,
                    o.quiet,
                    {}},
                   specs);
  result.directory = batch.directory();
  batch.create_folders();
  result.samples.assign(targets.size(), std::vector<AcquireSample>(specs.size()));
  ToneCache cache(env);
  FrameEnvironments frames(env);
  batch.run([&](std::size_t i, const FrameSpec& spec, nlohmann::json&) {
    const FrameEnvironments::Lease frame_env = frames.lease();
    const Environment& at = frame_env->at(spec.camera);
    std::vector<double> coverage;
    const ToneFrame frame = frames_one_to_three(at, spec, frame_env->tones(cache), coverage);
    for (std::size_t t = 0; t < targets.size(); ++t)
      result.samples[t][i] =
          measure_target(at, legend, targets[t], spec, frame.tone, frame.face, model);
  });
  batch.end();  // interrupted: no report of a part of the frames

  nlohmann::json targets_json = nlohmann::json::array();
  std::ostringstream csv;
  csv << "target," << sample_csv_header() << "\n";
  std::vector<std::string> lines;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    result.targets.push_back(targets[t].name);
    targets_json.push_back(target_report(targets[t], result.samples[t], legend, csv, lines));
  }
  const nlohmann::json doc = acquire_json(o, path, specs.front(), model, std::move(targets_json));
  write_text_atomically(result.directory / "acquire.json", doc.dump(2) + "\n");
  write_text_atomically(result.directory / "acquire.csv", csv.str());
  if (o.chart) write_chart(result.directory);
  if (!o.quiet) {
    for (const std::string& line : lines) fmt::print("{}\n", line);
    fmt::print("acquisition figures of {} frames: {}\n", specs.size(),
               (result.directory / "acquire.json").string());
  }
  return result;
}

}  // namespace aeoss
