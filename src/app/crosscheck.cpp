#include "app/crosscheck.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "app/batch.hpp"
#include "app/frame_terrain.hpp"
#include "app/pipeline.hpp"
#include "core/stopwatch.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "output/output.hpp"
#include "output/rgb_image.hpp"
#include "raycast/raycast.hpp"
#include "scene/scene.hpp"

namespace aeoss {

namespace {

constexpr std::size_t csv_pairs = 8;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

nlohmann::json pair_json(const ObjectPair& p, const Environment& env) {
  return {{"scan_object", object_name(env, p.scan_object)},
          {"ray_object", object_name(env, p.ray_object)},
          {"interior_disagreement", p.interior()},
          {"scan_line_wrong", p.scan_line_wrong},
          {"ray_casting_wrong", p.ray_casting_wrong},
          {"coplanar", p.coplanar},
          {"edge_disagreement", p.edge}};
}

nlohmann::json tone_json(const ToneDifference& t) {
  return {{"tone_rmse", t.rmse()},
          {"tone_max", t.max_abs},
          {"tone_outlier_fraction", t.outlier_fraction()}};
}

nlohmann::json figures_json(const Comparison& c) {
  return {{"agreement", c.agreement},
          {"edge_disagreement", c.edge_disagreement},
          {"interior_disagreement", c.interior_disagreement},
          {"scan_line_wrong", c.scan_line_wrong},
          {"ray_casting_wrong", c.ray_casting_wrong},
          {"coplanar", c.coplanar},
          {"scan_line_holes", c.scan_line_holes},
          {"ray_casting_holes", c.ray_casting_holes}};
}

std::string diff_file_name(int frame, int frame_count) {
  const int digits = std::max(4, static_cast<int>(std::to_string(frame_count).size()));
  return fmt::format("crosscheck_{:0{}d}.png", frame, digits);
}

}  // namespace

void setup_crosscheck(CLI::App& app, CrosscheckOptions& o) {
  auto* cmd = app.add_subcommand(
      "crosscheck", "compare scan-line visibility with Embree ray casting per frame: CSV and JSON");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--out", o.out, "output folder; reports go to OUT/<sequence>/ (default: out)");
  cmd->add_option("--frames", o.frames,
                  "frames to check: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  cmd->add_option("--fail-below", o.fail_below,
                  "fail (exit 1) if any frame's agreement is below this fraction")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--diff-images", o.diff_images, "write a false-colour difference PNG per frame");
  add_threads_option(*cmd, o.threads);
  cmd->add_option("--flicker", o.flicker,
                  "also measure flicker: scan-line, 1 ray and NxN rays per element")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--flicker-reference", o.flicker_reference,
                  "rays per element (RxR) of the flicker reference (default 12)")
      ->check(CLI::Range(2, 32));
  cmd->add_flag("--antialiased", o.antialiased,
                "also check the anti-aliased output against Embree at NxN rays per element");
  cmd->add_option("--supersample", o.supersample,
                  "rays per element (NxN) of the --antialiased check (default 4)")
      ->check(CLI::Range(2, 16));
  add_quiet_flag(*cmd, o.quiet);
}

std::string crosscheck_csv_header() {
  return "frame,agreement,edge_disagreement,interior_disagreement,scan_ms,embree_ms,"
         "scan_line_wrong,ray_casting_wrong,coplanar,pairs";
}

std::string crosscheck_csv_row(const FrameCheck& f, const Environment& env) {
  const Comparison& c = f.comparison;
  std::string pairs;
  for (std::size_t i = 0; i < std::min(csv_pairs, c.pairs.size()); ++i) {
    const ObjectPair& p = c.pairs[i];
    if (i) pairs += ';';
    pairs += fmt::format("{}>{}:{}:{}:{}", object_name(env, p.scan_object),
                         object_name(env, p.ray_object), p.interior(), p.coplanar, p.edge);
  }
  return fmt::format("{},{:.6f},{},{},{:.3f},{:.3f},{},{},{},{}", f.frame, c.agreement,
                     c.edge_disagreement, c.interior_disagreement, f.scan_ms, f.embree_ms,
                     c.scan_line_wrong, c.ray_casting_wrong, c.coplanar, csv_quoted(pairs));
}

namespace {

/// One frame point-sampled against one ray per element (and with --antialiased, the
/// anti-aliased frame against N×N rays); with --diff-images its false-colour picture.
FrameCheck check_frame(const CrosscheckOptions& o, const Environment& env, const RayCaster& caster,
                       ToneCache& tone_cache, const FrameSpec& spec,
                       const std::filesystem::path& diff_image) {
  // Point-sampled visibility is what a ray through each element's centre answers.
  const RenderedFrame frame = render_frame(env, spec, tone_cache, true);
  const auto t = steady_clock::now();
  const Visibility seen = caster.cast(spec.camera);
  FrameCheck check;
  check.frame = spec.frame;
  check.embree_ms = ms_since(t);
  check.scan_ms = frame.times.view_ms + frame.times.scan_ms;
  check.comparison = compare_visibility(env, frame.visible, frame.visible_depth, seen);
  if (o.diff_images)
    write_png_rgb8(diff_image, spec.camera.width, spec.camera.height,
                   false_colour(check.comparison, frame.visible));
  check.comparison.classes = {};
  if (!o.antialiased) return check;
  // The frame as users get it: anti-aliased, against the majority of N×N rays.
  std::optional<RenderedFrame> own;
  if (!spec.render.antialias) {
    FrameSpec aa_spec = spec;
    aa_spec.render.antialias = true;
    own = render_frame(env, aa_spec, tone_cache);
  }
  const RenderedFrame& aa = own ? *own : frame;
  const SampleTones tones{face_tones(env, spec.conditions),
                          static_cast<float>(spec.conditions.sky_tone), spec.conditions.fog};
  const Supersampled rays = caster.cast_supersampled(spec.camera, o.supersample, &tones);
  check.antialiased = compare_antialiased(env, aa.tones.face, aa.tones.depth, rays);
  check.antialiased->classes = {};
  check.tones = compare_tones(aa.tones.tone, rays.tone);
  return check;
}

/// --flicker: frame after frame in order, since each pair needs its predecessor.
void measure_flicker_of(const CrosscheckOptions& o, const Environment& base,
                        const RayCaster& base_caster, const std::vector<FrameSpec>& specs,
                        CrosscheckSummary& summary) {
  FlickerMeter scan_line, scan_line_point, ray, supersampled;
  FrameEnvironment frame_env(base);
  for (std::size_t done = 0; done < specs.size(); ++done) {
    if (const int signal = InterruptWatch::received())  // the pass's frames so far
      throw Interrupted(signal, done, specs.size());
    const FrameSpec& spec = specs[done];
    const Environment& env = frame_env.at(spec.camera);
    const RayCaster& caster = frame_env.caster(base_caster);
    const RenderedFrame frame = render_frame(env, spec);
    FrameSpec point_spec = spec;
    point_spec.render.antialias = false;
    const RenderedFrame point = render_frame(env, point_spec);
    const SampleTones tones{face_tones(env, spec.conditions),
                            static_cast<float>(spec.conditions.sky_tone), spec.conditions.fog};
    const ToneImage reference =
        caster.cast_supersampled(spec.camera, o.flicker_reference, &tones).tone;
    scan_line.add(frame.tones.tone, reference);
    scan_line_point.add(point.tones.tone, reference);
    ray.add(caster.cast_supersampled(spec.camera, 1, &tones).tone, reference);
    supersampled.add(caster.cast_supersampled(spec.camera, o.flicker, &tones).tone, reference);
  }
  summary.scan_line_flicker = scan_line.result();
  summary.scan_line_point_flicker = scan_line_point.result();
  summary.ray_flicker = ray.result();
  summary.supersampled_flicker = supersampled.result();
}

/// The totals, the lowest agreement and the frames under --fail-below.
void tally(const CrosscheckOptions& o, CrosscheckSummary& summary) {
  for (const FrameCheck& f : summary.frames) {
    accumulate(summary.total, f.comparison);
    if (summary.lowest_agreement_frame == 0 || f.comparison.agreement < summary.lowest_agreement) {
      summary.lowest_agreement = f.comparison.agreement;
      summary.lowest_agreement_frame = f.frame;
    }
    if (o.fail_below && f.comparison.agreement < *o.fail_below) summary.below.push_back(f.frame);
    if (f.antialiased) {
      if (!summary.antialiased_total) summary.antialiased_total.emplace();
      accumulate(*summary.antialiased_total, *f.antialiased);
      accumulate(summary.tones, f.tones);
      summary.antialiased_lowest = std::min(summary.antialiased_lowest, f.antialiased->agreement);
    }
  }
}

/// The median over the frames of one figure.
double median_of(const CrosscheckSummary& summary, double (*figure)(const FrameCheck&)) {
  std::vector<double> v;
  for (const FrameCheck& f : summary.frames) v.push_back(figure(f));
  return median(v);
}
double agreement_of(const FrameCheck& f) { return f.comparison.agreement; }
double scan_ms_of(const FrameCheck& f) { return f.scan_ms; }
double embree_ms_of(const FrameCheck& f) { return f.embree_ms; }

nlohmann::json frame_json(const FrameCheck& f, const Environment& env) {
  nlohmann::json record = figures_json(f.comparison);
  if (f.antialiased) {
    record["antialiased"] = figures_json(*f.antialiased);
    record["antialiased"].update(tone_json(f.tones));
  }
  record["frame"] = f.frame;
  record["scan_ms"] = f.scan_ms;
  record["embree_ms"] = f.embree_ms;
  nlohmann::json pairs = nlohmann::json::array();
  for (const ObjectPair& p : f.comparison.pairs) pairs.push_back(pair_json(p, env));
  record["pairs"] = pairs;
  return record;
}

nlohmann::json flicker_json(const Flicker& f) {
  return {{"flicker", f.flicker},
          {"blink_fraction", f.blink_fraction},
          {"blinks", f.blinks},
          {"static_elements", f.static_elements},
          {"frame_pairs", f.frame_pairs}};
}

/// crosscheck.json.
nlohmann::json report_json(const CrosscheckOptions& o, const FlightPath& path,
                           const Environment& env, const CrosscheckSummary& summary) {
  nlohmann::json per_frame = nlohmann::json::array();
  std::size_t frames_with_interior = 0;
  for (const FrameCheck& f : summary.frames) {
    per_frame.push_back(frame_json(f, env));
    frames_with_interior += f.comparison.interior_disagreement > 0;
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const ObjectPair& p : summary.total.pairs) pairs.push_back(pair_json(p, env));
  nlohmann::json report = {
      {"sequence", path.name},
      {"flightpath", o.flightpath.string()},
      {"scene", env.name},
      {"frames_checked", summary.frames.size()},
      {"resolution", {path.width, path.height}},
      {"totals", figures_json(summary.total)},
      {"lowest_agreement", summary.lowest_agreement},
      {"lowest_agreement_frame", summary.lowest_agreement_frame},
      {"median_agreement", median_of(summary, agreement_of)},
      {"frames_with_interior_disagreement", frames_with_interior},
      {"median_scan_ms", median_of(summary, scan_ms_of)},
      {"median_embree_ms", median_of(summary, embree_ms_of)},
      {"pairs", pairs},
      {"fail_below", o.fail_below ? nlohmann::json(*o.fail_below) : nlohmann::json(nullptr)},
      {"passed", summary.below.empty()},
      {"frames", per_frame}};
  if (o.flicker > 0)
    report["flicker"] = {{"supersample", o.flicker},
                         {"reference", o.flicker_reference},
                         {"scan_line", flicker_json(*summary.scan_line_flicker)},
                         {"scan_line_point", flicker_json(*summary.scan_line_point_flicker)},
                         {"ray", flicker_json(*summary.ray_flicker)},
                         {"supersampled", flicker_json(*summary.supersampled_flicker)}};
  if (summary.antialiased_total) {
    nlohmann::json aa = figures_json(*summary.antialiased_total);
    aa.update(tone_json(summary.tones));
    aa["lowest_agreement"] = summary.antialiased_lowest;
    aa["supersample"] = o.supersample;
    report["antialiased"] = aa;
  }
  return report;
}

/// crosscheck.csv.
std::string report_csv(const Environment& env, const CrosscheckSummary& summary) {
  std::string csv = crosscheck_csv_header() + "\n";
  for (const FrameCheck& f : summary.frames) csv += crosscheck_csv_row(f, env) + "\n";
  return csv;
}

void print_summary(const CrosscheckOptions& o, const FlightPath& path, const Environment& env,
                   const CrosscheckSummary& summary) {
  const Comparison& total = summary.total;
  fmt::print("crosscheck {}: {} frames, lowest agreement {:.6f} (frame {}), median {:.6f}\n",
             path.name, summary.frames.size(), summary.lowest_agreement,
             summary.lowest_agreement_frame, median_of(summary, agreement_of));
  fmt::print(
      "  edge_disagreement {}, interior_disagreement {} (scan-line wrong {}, ray casting wrong "
      "{}), "
      "coplanar {}\n",
      total.edge_disagreement, total.interior_disagreement, total.scan_line_wrong,
      total.ray_casting_wrong, total.coplanar);
  for (std::size_t i = 0; i < std::min<std::size_t>(5, total.pairs.size()); ++i) {
    const ObjectPair& p = total.pairs[i];
    if (p.interior() + p.coplanar == 0) break;
    fmt::print("  {} (scan-line) / {} (ray): {} interior, {} coplanar\n",
               object_name(env, p.scan_object), object_name(env, p.ray_object), p.interior(),
               p.coplanar);
  }
  if (summary.antialiased_total) {
    const Comparison& a = *summary.antialiased_total;
    fmt::print(
        "  anti-aliased against {}x{} rays per element: lowest agreement {:.6f}, "
        "edge_disagreement {}, interior_disagreement {} (scan-line wrong {}, ray casting "
        "wrong {}), coplanar {}; tone RMSE {:.3f}, max {:.2f}, {:.6f} of elements more than 8 "
        "levels off\n",
        o.supersample, o.supersample, summary.antialiased_lowest, a.edge_disagreement,
        a.interior_disagreement, a.scan_line_wrong, a.ray_casting_wrong, a.coplanar,
        summary.tones.rmse(), summary.tones.max_abs, summary.tones.outlier_fraction());
  }
  if (o.flicker > 0) {
    const Flicker &a = *summary.scan_line_flicker, &p = *summary.scan_line_point_flicker,
                  &b = *summary.ray_flicker, &c = *summary.supersampled_flicker;
    fmt::print(
        "  flicker (tone levels, blink fraction) against {}x{} rays per element: scan-line "
        "{:.4f}, {:.6f}; scan-line point sampled {:.4f}, {:.6f}; 1 ray {:.4f}, {:.6f}; "
        "{}x{} rays {:.4f}, {:.6f}\n",
        o.flicker_reference, o.flicker_reference, a.flicker, a.blink_fraction, p.flicker,
        p.blink_fraction, b.flicker, b.blink_fraction, o.flicker, o.flicker, c.flicker,
        c.blink_fraction);
  }
  fmt::print("  median scan-line {:.2f} ms, Embree {:.2f} ms per frame; {}\n",
             median_of(summary, scan_ms_of), median_of(summary, embree_ms_of),
             (summary.directory / "crosscheck.csv").string());
}

}  // namespace

CrosscheckSummary run_crosscheck(const CrosscheckOptions& o) {
  // Read and check everything before anything is written.
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_flight_scene(path);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  if (o.flicker > 0 && o.flicker_reference <= o.flicker)
    throw InputError({"--flicker-reference"}, std::to_string(o.flicker_reference),
                     "must be more rays per element than --flicker " + std::to_string(o.flicker));
  const RayCaster caster(env);  // before the thread limit, as Embree's build has always run
  FrameBatch batch(
      {o.out / path.name, path.frame_count, ImageFormat::png8, o.threads, false, o.quiet, {}},
      frame_specs(path, env, selected));

  CrosscheckSummary summary;
  summary.directory = batch.directory();
  batch.create_folders();
  summary.frames.resize(batch.specs().size());
  ToneCache tone_cache(env);
  FrameEnvironments frame_envs(env);
  batch.run([&](std::size_t i, const FrameSpec& spec, nlohmann::json&) {
    const auto diff_image = summary.directory / diff_file_name(spec.frame, path.frame_count);
    // A per-frame terrain (app/frame_terrain.hpp) is cast against itself.
    const FrameEnvironments::Lease frame_env = frame_envs.lease();
    const Environment& at = frame_env->at(spec.camera);
    summary.frames[i] = check_frame(o, at, frame_env->caster(caster), frame_env->tones(tone_cache),
                                    spec, diff_image);
  });
  batch.end();  // interrupted: no report of a part of the frames
  if (o.flicker > 0) measure_flicker_of(o, env, caster, batch.specs(), summary);

  tally(o, summary);
  write_text_atomically(summary.directory / "crosscheck.csv", report_csv(env, summary));
  write_text_atomically(summary.directory / "crosscheck.json",
                        report_json(o, path, env, summary).dump(2) + "\n");
  if (!o.quiet) print_summary(o, path, env, summary);
  if (!summary.below.empty()) {
    std::string frames;
    for (std::size_t i = 0; i < summary.below.size() && i < 10; ++i)
      frames += (i ? "," : "") + std::to_string(summary.below[i]);
    if (summary.below.size() > 10) frames += ",...";
    throw CrosscheckFailed(
        fmt::format("crosscheck: {} of {} frames have agreement below --fail-below {} (lowest "
                    "{:.6f}, frame {}); frames {}",
                    summary.below.size(), summary.frames.size(), *o.fail_below,
                    summary.lowest_agreement, summary.lowest_agreement_frame, frames));
  }
  return summary;
}

}  // namespace aeoss
