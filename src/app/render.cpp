#include "app/render.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>

#include "app/batch.hpp"
#include "app/frame_terrain.hpp"
#include "app/pipeline.hpp"
#include "app/truth_verb.hpp"
#include "core/stopwatch.hpp"
#include "flight/flight_path.hpp"
#include "output/image_codec.hpp"
#include "output/output.hpp"
#include "output/tape.hpp"
#include "raycast/raycast.hpp"
#include "raycast/visibility_compare.hpp"
#include "scene/scene.hpp"

namespace aeoss {

void setup_render(CLI::App& app, RenderOptions& o) {
  auto* cmd =
      app.add_subcommand("render", "render every frame of a flight path into OUT/<sequence>/");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--frames", o.frames,
                  "frames to render: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  add_threads_option(*cmd, o.threads);
  cmd->add_option("--seed", o.seed, "noise seed (default: the flight path's)")
      ->check(unsigned_integer_check());
  add_sensor_options(*cmd, o.preset, o.sets, "the flight path's");
  cmd->add_option("--format", o.format,
                  "frame format: " + known_names<ImageFormat>() + " (default: png)");
  cmd->add_flag("--tape", o.tape, "also write each frame before Frame 4 as OpenEXR into tape/");
  cmd->add_flag("--resume", o.resume, "skip frames already written and valid");
  cmd->add_flag("--count-frames", o.count_frames,
                "print the number of frames selected and write nothing");
  cmd->add_flag("--crosscheck", o.crosscheck,
                "cast one Embree ray per element and report face-id agreement");
  add_quiet_flag(*cmd, o.quiet);
  cmd->add_flag("--truth", o.truth,
                "also write the ground truth (object, class, range images; COCO) into truth/");
  cmd->add_option("--truth-min-pixels", o.truth_min_pixels,
                  "visible pixels under which an object is marked below_threshold (default 4)")
      ->check(CLI::NonNegativeNumber);
  add_truth_compression_option(*cmd, "--truth-compression", o.truth_compression);
}

namespace {

/// Frames 1–3 of a frame automatic gain needs, reduced to its tone histogram.
ToneHistogram tone_histogram_of(const FlightPath& path, FrameEnvironments& frames,
                                const Environment& env, int frame) {
  FrameSpec spec = frame_spec(path, env, frame);
  sensor_preset("visual", spec.sensor);  // Frame 4 plays no part in the tones
  const FrameEnvironments::Lease frame_env = frames.lease();
  return tone_histogram(render_frame(frame_env->at(spec.camera), spec).tones.tone);
}

nlohmann::json faces_json(const ViewStats& s) {
  return {{"total", s.faces},
          {"kept", s.kept},
          {"culled_back", s.culled_back},
          {"culled_outside", s.culled_outside},
          {"culled_cluster", s.culled_cluster},
          {"dropped", s.dropped},
          {"occluded", s.occluded},
          {"units",
           {{"culled_cluster", s.culled_cluster_units},
            {"occluded", s.occluded_units},
            {"dropped", s.dropped_units}}},
          {"depth_units", s.depth_units}};
}

/// The cross-check figures of one frame (`--crosscheck`).
nlohmann::json crosscheck_json(const Comparison& c, double embree_ms) {
  return {{"agreement", c.agreement},
          {"edge_disagreement", c.edge_disagreement},
          {"interior_disagreement", c.interior_disagreement},
          {"coplanar", c.coplanar},
          {"embree_ms", embree_ms}};
}

void print_crosscheck(const FrameBatch& batch, const std::vector<double>& agreement) {
  double worst = 1.0;
  for (std::size_t i : batch.todo()) {
    fmt::print("crosscheck frame {:>4}: agreement {:.4f}\n", batch.specs()[i].frame, agreement[i]);
    worst = std::min(worst, agreement[i]);
  }
  fmt::print("crosscheck: lowest agreement {:.4f} over {} frames\n", worst, batch.todo().size());
}

/// Every selected frame's specification with the command line's seed and sensor choice.
std::vector<FrameSpec> render_specs(const RenderOptions& o, const SensorChoice& choice,
                                    const FlightPath& path, const Environment& env,
                                    const std::vector<int>& selected) {
  std::vector<FrameSpec> specs = frame_specs(path, env, selected);
  for (FrameSpec& spec : specs) {
    if (o.seed) spec.seed = *o.seed;
    spec.sensor = choice.settings_for(spec.sensor, spec, path.sensor_where);
  }
  return specs;
}

std::filesystem::path tape_path(const std::filesystem::path& dir, int frame, int frame_count) {
  return dir / "tape" / tape_file_name(frame, frame_count);
}

/// What rendering one frame needs besides its specification.
struct FrameRenderer {
  const RenderOptions& o;
  const FlightPath& path;
  const Environment& env;
  const FrameBatch& batch;
  ImageFormat format;
  ToneCache& tone_cache;
  FrameEnvironments& frames;  ///< the per-frame terrain, when it has levels
  const std::map<int, ToneHistogram>& histograms;
  const RayCaster* caster;         ///< --crosscheck
  TruthWriter* truth;              ///< --truth
  std::vector<double>& agreement;  ///< per selected frame, with --crosscheck

  /// Frames 1–4, the frame file (and tape frame, truth), and the record's per-run fields.
  void operator()(std::size_t i, const FrameSpec& spec, nlohmann::json& record) const {
    const FrameEnvironments::Lease frame_env = frames.lease();
    const Environment& at = frame_env->at(spec.camera);
    std::vector<double> coverage;
    const RenderedFrame frame =
        render_frame(at, spec, frame_env->tones(tone_cache), caster != nullptr,
                     auto_gain_range(spec, histograms), truth ? &coverage : nullptr);
    const auto written = steady_clock::now();
    naming_frame(spec.frame, [&] {
      write_frame(batch.directory() / batch.file(i), frame.display, format,
                  frame_description(record));
      if (o.tape)
        write_tape_frame(tape_path(batch.directory(), spec.frame, path.frame_count),
                         {spec,
                          {path.name, path.frame_count, path.fps},
                          frame.tones.tone,
                          frame.tones.depth,
                          frame.tones.face});
    });
    const double write_ms = ms_since(written);
    if (truth) {
      // The truth's time: the objects' coverage (taken in render_frame) and its writing;
      // no other stage's time holds either.
      const auto t0 = steady_clock::now();
      record["truth"] = truth->write(at, spec, frame.tones, coverage, batch.file(i));
      record["truth"]["ms"] = frame.times.coverage_ms + ms_since(t0);
    }
    record["faces"] = faces_json(frame.stats);
    record["timings_ms"] = {{"illuminate", frame.times.illuminate_ms},
                            {"view", frame.times.view_ms},
                            {"scan", frame.times.scan_ms},
                            {"sensor", frame.times.sensor_ms},
                            {"write", write_ms}};
    if (caster) {
      const RayCaster& frame_caster = frame_env->caster(*caster);  // the frame's terrain
      const auto t0 = steady_clock::now();
      const Visibility seen = frame_caster.cast(spec.camera);
      const double ms = ms_since(t0);
      const Comparison c = compare_visibility(at, frame.visible, frame.visible_depth, seen);
      agreement[i] = c.agreement;
      record["crosscheck"] = crosscheck_json(c, ms);
    }
  }
};

}  // namespace

RenderSummary run_render(const RenderOptions& o) {
  const auto started = steady_clock::now();
  // Read and check everything before anything is written.
  const ImageFormat format = image_format_option(o.format);
  const SensorChoice choice(o.preset, o.sets);
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_flight_scene(path);
  check_targets(path, env);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  if (o.count_frames) {
    fmt::print("{}\n", selected.size());
    return {o.out / path.name, {}, {}, {}};
  }
  std::vector<FrameSpec> specs = render_specs(o, choice, path, env, selected);
  if (!o.quiet)
    for (const std::string& warning : path_warnings(path, env))
      fmt::print(stderr, "aeoss: warning: {}\n", warning);
  std::unique_ptr<RayCaster> caster;
  if (o.crosscheck) caster = std::make_unique<RayCaster>(env);

  // Frames other than PNG, the tape and the resume's checks go through the image codec:
  // its module is loaded now, before anything is written, so that it cannot fail later.
  if (uses_image_codec(format) || o.tape || o.resume) (void)codec::image_codec();

  const std::size_t n = specs.size();
  FrameBatch batch({o.out / path.name, path.frame_count, format, o.threads, o.resume, o.quiet,
                    o.tape ? std::vector<std::string>{"tape"} : std::vector<std::string>{}},
                   std::move(specs));
  batch.skip_done([&](const FrameSpec& spec) {
    return !o.tape || exists(tape_path(batch.directory(), spec.frame, path.frame_count));
  });
  batch.create_folders();
  std::unique_ptr<TruthWriter> truth;
  if (o.truth) {
    truth = std::make_unique<TruthWriter>(env, batch.directory(), path.frame_count,
                                          o.truth_min_pixels, o.truth_compression);
    // --resume: a frame whose truth files are missing is rendered again.
    batch.redo([&](const FrameSpec& spec) { return !truth->has_frame(spec.frame); });
  }
  ToneCache tone_cache(env);
  FrameEnvironments frames(env);
  const std::map<int, ToneHistogram> histograms =
      batch.auto_gain_histograms([&](int f) { return tone_histogram_of(path, frames, env, f); });
  std::vector<double> agreement(caster ? n : 0, 0.0);
  batch.run(FrameRenderer{o, path, env, batch, format, tone_cache, frames, histograms, caster.get(),
                          truth.get(), agreement});

  nlohmann::json header = {{"sequence", path.name},
                           {"flightpath", o.flightpath.string()},
                           {"scene", env.name},
                           {"fps", path.fps},
                           {"tape", o.tape}};
  if (truth) header["truth"] = truth->legend();
  batch.write_manifest(header);
  batch.end();
  if (truth) truth->finish(path.name);
  const std::size_t done = batch.todo().size();
  if (!o.quiet) {
    if (caster) print_crosscheck(batch, agreement);
    fmt::print("rendered {} frames of {} in {:.1f} s{}: {}/{}\n", done, path.name,
               seconds_since(started), n > done ? fmt::format(" ({} already done)", n - done) : "",
               batch.directory().string(), frame_file_pattern(path.frame_count, format));
  }
  return {batch.directory(), batch.files(), batch.completed(), agreement};
}

}  // namespace aeoss
