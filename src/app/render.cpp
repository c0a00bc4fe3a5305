#include "app/render.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <memory>

#include "app/pipeline.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "raycast/compare.hpp"
#include "raycast/raycast.hpp"
#include "scene/scene.hpp"

namespace aeoss {

void setup_render(CLI::App& app, RenderOptions& o) {
  auto* cmd = app.add_subcommand("render", "render every frame of a flight path into OUT/<sequence>/");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--frames", o.frames, "frames to render: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o.seed, "noise seed (default: the flight path's)");
  cmd->add_flag("--crosscheck", o.crosscheck, "cast one Embree ray per element and report face-id agreement");
  cmd->add_flag("--quiet", o.quiet, "print nothing but errors");
}

RenderSummary run_render(const RenderOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  // Read and check everything before anything is written.
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_scene(path.scene);
  std::vector<int> selected;
  try {
    selected = parse_frame_selection(o.frames, path.frame_count);
  } catch (const std::invalid_argument& e) {
    throw InputError({"--frames"}, o.frames, e.what());
  }
  std::vector<FrameSpec> specs;
  for (int f : selected) {
    specs.push_back(frame_spec(path, env, f));
    if (o.seed) specs.back().seed = *o.seed;
  }
  std::unique_ptr<RayCaster> caster;
  if (o.crosscheck) caster = std::make_unique<RayCaster>(env);

  RenderSummary summary;
  summary.directory = o.out / path.name;
  std::error_code ec;
  std::filesystem::create_directories(summary.directory, ec);
  if (ec)
    throw OutputError(fmt::format("{}: cannot create: {}", summary.directory.string(), ec.message()));

  const std::size_t n = specs.size();
  summary.files.resize(n);
  summary.agreement.assign(caster ? n : 0, 0.0);
  std::vector<nlohmann::json> records(n);
  ToneCache tone_cache(env);
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);

  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const FrameSpec& spec = specs[i];
    const RenderedFrame frame = render_frame(env, spec, tone_cache, caster != nullptr);
    const std::string name = frame_file_name(spec.frame, path.frame_count);
    write_png8(summary.directory / name, frame.display);
    nlohmann::json record = frame_record(spec, name);
    record["faces"] = {{"total", frame.stats.faces},
                       {"kept", frame.stats.kept},
                       {"culled_back", frame.stats.culled_back},
                       {"culled_outside", frame.stats.culled_outside}};
    record["timings_ms"] = {{"illuminate", frame.times.illuminate_ms},
                            {"view", frame.times.view_ms},
                            {"scan", frame.times.scan_ms},
                            {"sensor", frame.times.sensor_ms}};
    if (caster) {
      const auto t = clock::now();
      const Visibility seen = caster->cast(spec.camera);
      const double ms = std::chrono::duration<double, std::milli>(clock::now() - t).count();
      const Comparison c = compare_visibility(env, frame.visible, frame.visible_depth, seen);
      summary.agreement[i] = c.agreement;
      record["crosscheck"] = {{"agreement", c.agreement},
                              {"edge_disagreement", c.edge_disagreement},
                              {"interior_disagreement", c.interior_disagreement},
                              {"coplanar", c.coplanar},
                              {"embree_ms", ms}};
    }
    summary.files[i] = name;
    records[i] = std::move(record);
  });

  nlohmann::json manifest = {{"sequence", path.name},
                             {"flightpath", o.flightpath.string()},
                             {"scene", env.name},
                             {"fps", path.fps},
                             {"frame_count", path.frame_count},
                             {"pattern", frame_file_pattern(path.frame_count)},
                             {"frames", records}};
  write_text_atomically(summary.directory / "manifest.json", manifest.dump(2) + "\n");

  if (!o.quiet) {
    if (caster) {
      for (std::size_t i = 0; i < n; ++i)
        fmt::print("crosscheck frame {:>4}: agreement {:.4f}\n", specs[i].frame, summary.agreement[i]);
      double worst = 1.0;
      for (double a : summary.agreement) worst = std::min(worst, a);
      fmt::print("crosscheck: lowest agreement {:.4f} over {} frames\n", worst, n);
    }
    const double seconds = std::chrono::duration<double>(clock::now() - started).count();
    fmt::print("rendered {} frames of {} in {:.1f} s: {}/{}\n", n, path.name, seconds,
               summary.directory.string(), frame_file_pattern(path.frame_count));
  }
  return summary;
}

}  // namespace aeoss
