#include "app/render.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <memory>

#include "app/batch.hpp"
#include "app/interrupt.hpp"
#include "app/pipeline.hpp"
#include "app/truth_verb.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "raycast/compare.hpp"
#include "output/tape.hpp"
#include "raycast/raycast.hpp"
#include "scene/scene.hpp"

namespace aeoss {

void setup_render(CLI::App& app, RenderOptions& o) {
  auto* cmd =
      app.add_subcommand("render", "render every frame of a flight path into OUT/<sequence>/");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--frames", o.frames,
                  "frames to render: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o.seed, "noise seed (default: the flight path's)")
      ->check(unsigned_integer_check());
  cmd->add_option("--preset", o.preset,
                  "sensor preset replacing the flight path's: visual, flir, llltv");
  cmd->add_option("--set", o.sets, "sensor setting key=value (any [sensor] key; repeatable)");
  cmd->add_option("--format", o.format, "frame format: png, png16, tiff, exr (default: png)");
  cmd->add_flag("--tape", o.tape, "also write each frame before Frame 4 as OpenEXR into tape/");
  cmd->add_flag("--resume", o.resume, "skip frames already written and valid");
  cmd->add_flag("--count-frames", o.count_frames,
                "print the number of frames selected and write nothing");
  cmd->add_flag("--crosscheck", o.crosscheck,
                "cast one Embree ray per element and report face-id agreement");
  cmd->add_flag("--quiet", o.quiet, "print nothing but errors");
  cmd->add_flag("--truth", o.truth,
                "also write the ground truth (object, class, range images; COCO) into truth/");
  cmd->add_option("--truth-min-pixels", o.truth_min_pixels,
                  "visible pixels under which an object is marked below_threshold (default 4)")
      ->check(CLI::NonNegativeNumber);
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// Frames 1–3 of the frames automatic gain needs, reduced to their tone histograms.
std::map<int, ToneHistogram> tone_histograms(const FlightPath& path, const Environment& env,
                                             const std::vector<int>& frames) {
  std::vector<ToneHistogram> h(frames.size());
  tbb::parallel_for(std::size_t{0}, frames.size(), [&](std::size_t i) {
    if (InterruptWatch::received()) return;  // the run ends before its first frame
    FrameSpec spec = frame_spec(path, env, frames[i]);
    sensor_preset("visual", spec.sensor);  // Frame 4 plays no part in the tones
    h[i] = tone_histogram(render_frame(env, spec).tones.tone);
  });
  std::map<int, ToneHistogram> out;
  for (std::size_t i = 0; i < frames.size(); ++i) out.emplace(frames[i], h[i]);
  return out;
}

}  // namespace

RenderSummary run_render(const RenderOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  // Read and check everything before anything is written.
  const std::optional<ImageFormat> format = parse_image_format(o.format);
  if (!format)
    throw UsageError("--format: \"" + o.format + "\" is not one of png, png16, tiff, exr");
  const SensorChoice choice(o.preset, o.sets);
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_scene(path.scene);
  check_targets(path, env);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  if (o.count_frames) {
    fmt::print("{}\n", selected.size());
    return {o.out / path.name, {}, {}, {}};
  }
  std::vector<FrameSpec> specs = frame_specs(path, env, selected);
  for (FrameSpec& spec : specs) {
    if (o.seed) spec.seed = *o.seed;
    spec.sensor = choice.settings_for(spec.sensor, spec, path.sensor_where);
  }
  if (!o.quiet)
    for (const std::string& warning : path_warnings(path, env)) fmt::print(stderr, "aeoss: warning: {}\n", warning);

  RenderSummary summary;
  summary.directory = o.out / path.name;
  const std::size_t n = specs.size();
  summary.files.resize(n);
  summary.agreement.assign(o.crosscheck ? n : 0, 0.0);
  std::vector<nlohmann::json> records(n);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i) {
    summary.files[i] = frame_file_name(specs[i].frame, path.frame_count, *format);
    records[i] = frame_record(specs[i], summary.files[i]);
    const bool done =
        o.resume &&
        frame_is_valid(summary.directory / summary.files[i], specs[i].camera.width,
                       specs[i].camera.height, frame_description(records[i])) &&
        (!o.tape || std::filesystem::exists(summary.directory / "tape" /
                                            tape_file_name(specs[i].frame, path.frame_count)));
    if (!done) todo.push_back(i);
  }
  std::unique_ptr<RayCaster> caster;
  if (o.crosscheck) caster = std::make_unique<RayCaster>(env);

  const InterruptWatch interrupt_watch;
  create_output_folder(summary.directory);
  if (o.tape) create_output_folder(summary.directory / "tape");
  if (o.resume) remove_stale_output(summary.directory, o.tape);
  std::unique_ptr<TruthWriter> truth;
  if (o.truth) {
    truth = std::make_unique<TruthWriter>(env, summary.directory, path.frame_count,
                                          o.truth_min_pixels);
    // --resume: a frame whose truth files are missing is rendered again.
    std::vector<std::size_t> again;
    for (std::size_t i = 0, t = 0; i < n; ++i) {
      if (t < todo.size() && todo[t] == i) {
        ++t;
      } else if (!truth->has_frame(specs[i].frame)) {
        again.push_back(i);
      }
    }
    todo.insert(todo.end(), again.begin(), again.end());
    std::sort(todo.begin(), todo.end());
  }

  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);
  ToneCache tone_cache(env);

  std::vector<FrameSpec> pending;
  for (std::size_t i : todo) pending.push_back(specs[i]);
  const std::map<int, ToneHistogram> histograms =
      tone_histograms(path, env, auto_gain_frames(pending));

  Progress progress(todo.size(), o.quiet);
  std::vector<char> complete(todo.size(), 0);
  tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t t) {
    if (InterruptWatch::received()) return;  // frames in flight finish; no new ones start
    const std::size_t i = todo[t];
    const FrameSpec& spec = specs[i];
    std::vector<double> coverage;
    const RenderedFrame frame = render_frame(env, spec, tone_cache, caster != nullptr,
                                             auto_gain_range(spec, histograms),
                                             truth ? &coverage : nullptr);
    nlohmann::json& record = records[i];
    const auto written = clock::now();
    naming_frame(spec.frame, [&] {
      write_frame(summary.directory / summary.files[i], frame.display, *format,
                  frame_description(record));
      if (o.tape)
        write_tape_frame(
            summary.directory / "tape" / tape_file_name(spec.frame, path.frame_count),
            {spec, {path.name, path.frame_count, path.fps}, frame.tones.tone, frame.tones.depth,
             frame.tones.face});
    });
    if (truth) {
      const auto t0 = clock::now();
      record["truth"] = truth->write(spec, frame.tones, coverage, summary.files[i]);
      record["truth"]["ms"] = ms_since(t0);
    }
    record["faces"] = {{"total", frame.stats.faces},
                       {"kept", frame.stats.kept},
                       {"culled_back", frame.stats.culled_back},
                       {"culled_outside", frame.stats.culled_outside},
                       {"culled_cluster", frame.stats.culled_cluster},
                       {"dropped", frame.stats.dropped},
                       {"occluded", frame.stats.occluded},
                       {"units", {{"culled_cluster", frame.stats.culled_cluster_units},
                                  {"occluded", frame.stats.occluded_units},
                                  {"dropped", frame.stats.dropped_units}}},
                       {"depth_units", frame.stats.depth_units}};
    record["timings_ms"] = {{"illuminate", frame.times.illuminate_ms},
                            {"view", frame.times.view_ms},
                            {"scan", frame.times.scan_ms},
                            {"sensor", frame.times.sensor_ms},
                            {"write", ms_since(written)}};
    if (caster) {
      const auto t0 = clock::now();
      const Visibility seen = caster->cast(spec.camera);
      const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
      const Comparison c = compare_visibility(env, frame.visible, frame.visible_depth, seen);
      summary.agreement[i] = c.agreement;
      record["crosscheck"] = {{"agreement", c.agreement},
                              {"edge_disagreement", c.edge_disagreement},
                              {"interior_disagreement", c.interior_disagreement},
                              {"coplanar", c.coplanar},
                              {"embree_ms", ms}};
    }
    complete[t] = 1;
    progress.frame_done();
  });
  progress.finish();

  std::map<int, nlohmann::json> fresh;
  for (std::size_t t = 0; t < todo.size(); ++t) {
    if (!complete[t]) continue;
    const std::size_t i = todo[t];
    fresh.emplace(specs[i].frame, records[i]);
    summary.rendered.push_back(specs[i].frame);
  }
  nlohmann::json header = {{"sequence", path.name},
                           {"flightpath", o.flightpath.string()},
                           {"scene", env.name},
                           {"fps", path.fps},
                           {"tape", o.tape}};
  if (truth) header["truth"] = truth->legend();
  write_manifest(summary.directory, header, path.frame_count, *format, fresh);
  if (const int signal = InterruptWatch::received())
    throw Interrupted(signal, summary.rendered.size(), todo.size());

  if (truth) truth->finish(path.name);

  if (!o.quiet) {
    if (caster) {
      for (std::size_t i : todo)
        fmt::print("crosscheck frame {:>4}: agreement {:.4f}\n", specs[i].frame,
                   summary.agreement[i]);
      double worst = 1.0;
      for (std::size_t i : todo) worst = std::min(worst, summary.agreement[i]);
      fmt::print("crosscheck: lowest agreement {:.4f} over {} frames\n", worst, todo.size());
    }
    const double seconds = std::chrono::duration<double>(clock::now() - started).count();
    fmt::print("rendered {} frames of {} in {:.1f} s{}: {}/{}\n", todo.size(), path.name, seconds,
               n > todo.size() ? fmt::format(" ({} already done)", n - todo.size()) : "",
               summary.directory.string(), frame_file_pattern(path.frame_count, *format));
  }
  return summary;
}

}  // namespace aeoss
