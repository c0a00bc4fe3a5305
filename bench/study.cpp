// aeoss_study: the speed-against-accuracy study. Every choice that trades one for the
// other is timed and its error measured in this one process, on the same machine, in
// the same run, so that ratios between variants are meaningful. Writes
// OUT/results.json; scripts/study_charts.py turns it into charts and docs/performance.md.
//
//   aeoss_study [--out DIR] [--quick] [--repetitions N] [--only SECTION]
//
// Sections (the keys of results.json):
//  - visibility: scan-line point-sampled and anti-aliased, Embree at 1, 4 and 16 rays
//    per element, each against Embree at 16×16 rays per element (8×8 with --quick;
//    `reference_rays_per_element` says which) (the tone reference:
//    the mean of the sub-samples' fogged face tones). Curvature is off here, so that the
//    reference and the renderer shade faces alike and only visibility and edges differ.
//  - transfer: Frame 4's transfer functions (none, the seed's 5×5, uniform 5×5, the
//    Gaussian from its angular size, separable and direct) and the peers OpenCV
//    filter2D / sepFilter2D and OpenImageIO convolve: time of the filter alone on one
//    thread; discernibility of whole Frame 4 outputs (compare metrics) against the
//    seed's 5×5, beside the yardstick of two noise draws of the same frame.
//  - culling: the projected-size threshold swept over the fly-in, frame by frame: faces
//    kept, Frames 2+3 time, error against the full model before and after the transfer
//    function.
//  - fog: exact per element against per-span linear; curvature: a tank of few facets
//    with vertex normals against many flat facets, against a 256-facet smooth tank.
//  - scaling: Frames 2+3 time against faces (generated city blocks) and the whole
//    pipeline against pixels, on 1 and 2 threads (frames rendered concurrently, as the
//    renderer parallelizes: over frames); per city, like with like on one thread:
//    point-sampled visibility alone against one Embree ray per element (the
//    cross-check's caster and plain packets, raycast/packet_cast.hpp), the anti-aliased
//    tone image against Embree at 4×4 rays per element with tones.
//  - terrain: terrain levels of detail (scene/terrain_levels.hpp) on rough generated
//    height fields, 10 m spacing: against the grid's size (0.1 M to 11 M cells) the cost
//    of building the levels, of a frame's terrain and of Frames 2+3 along a low pass
//    (the full grid, every cell drawn, beside it while it fits), and against error_px
//    on the 0.3 M grid the error of the levels against the full grid (tone RMSE, the
//    largest shift of the skyline in elements) and the pop when tiles change level (the
//    same view drawn with the previous frame's levels and with its own).
//  - load: the load averages before and after each section.
//
// Times are medians of `--repetitions` runs, milliseconds, one frame on one thread
// unless a section says otherwise. --quick is the reduced form the test suite runs:
// small images, few frames, one repetition, and checks of what must hold whatever
// the machine (exit code 1 when one fails).
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "analysis/image_difference.hpp"
#include "analysis/oiio_convolve.hpp"
#include "app/frame_terrain.hpp"
#include "app/pipeline.hpp"
#include "core/memory.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/packet_cast.hpp"
#include "raycast/raycast.hpp"
#include "scan/scan.hpp"
#include "scene/models/box.hpp"
#include "scene/priority.hpp"
#include "scene/scene.hpp"
#include "scene/solid_builder.hpp"
#include "scene/terrain_levels.hpp"
#include "sensor/kernel.hpp"
#include "sensor/sensor.hpp"
#include "view/view.hpp"

namespace {

using namespace aeoss;
using json = nlohmann::json;
namespace fs = std::filesystem;

struct StudyOptions {
  fs::path out = "out/study";
  std::string only;  ///< one section alone (for its own figures; the page needs them all)
  bool quick = false;
  int repetitions = 5;
};

int repetitions = 5;
std::vector<std::string> failures;

void check(bool ok, const std::string& what) {
  if (!ok) {
    failures.push_back(what);
    fmt::print(stderr, "aeoss_study: check failed: {}\n", what);
  }
}

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Median wall time of `fn` over the study's repetitions, milliseconds.
double median_ms(const std::function<void()>& fn, int reps = -1) {
  std::vector<double> t;
  for (int i = 0; i < (reps > 0 ? reps : repetitions); ++i) {
    const double start = now_ms();
    fn();
    t.push_back(now_ms() - start);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

json difference_json(const ImageDifference& d) {
  return {{"rmse", d.rmse},
          {"psnr", std::isfinite(d.psnr) ? json(d.psnr) : json(nullptr)},
          {"ssim", d.ssim},
          {"max_difference", d.max_difference},
          {"share_over_threshold", d.share_over_threshold}};
}

/// Tone-level differences above 8 of 255 count as visible in `share_over_threshold`.
constexpr double visible_difference = 8.0;

ImageDifference differ(const ToneImage& a, const ToneImage& b) {
  return compare_images(a, b, visible_difference);
}

ToneImage display_tones(const DisplayImage& d) {
  ToneImage t(d.levels.width, d.levels.height);
  for (std::size_t i = 0; i < t.size(); ++i) t.pixels[i] = d.display8(i);
  return t;
}

FrameSpec with_resolution(FrameSpec spec, int width, int height) {
  // The horizontal field of view is kept; the vertical follows the aspect ratio.
  spec.camera.tan_half_v = spec.camera.tan_half_h * height / width;
  spec.camera.width = width;
  spec.camera.height = height;
  return spec;
}

/// A camera's field and raster: `half_h` the horizontal half-angle (radians), the
/// vertical following the aspect ratio; `near` metres.
void set_raster(Camera& camera, double half_h, int width, int height, double near) {
  camera.tan_half_h = std::tan(half_h);
  camera.width = width;
  camera.height = height;
  camera.tan_half_v = camera.tan_half_h * height / width;
  camera.near = near;
}

/// Frames 2+3 with explicit choices; the tone image and what the view stage kept.
struct ScanResult {
  ToneFrame tones;
  ViewStats stats;
};

ScanResult scan(const Environment& env, const SceneTones& tones, const FrameSpec& spec,
                bool antialias, double min_object_pixels = 0.0, FogMode fog = FogMode::exact) {
  ViewOptions vo;
  vo.min_object_pixels = min_object_pixels;
  vo.resolve_depth = spec.render.resolve_depth;
  // As the renderer runs them: interleaved, with occlusion culling as the path chooses.
  const VisibleFrame v =
      render_visible(env, tones, spec.camera, vo, antialias, spec.render.occlusion_culling);
  return {expand(v.vas, v.view, spec.camera, spec.conditions, fog), v.view.stats};
}

struct Sequence {
  FlightPath path;
  Environment env;
};

Sequence load(const std::string& flightpath) {
  FlightPath path = read_flight_path(fs::path(AEOSS_SOURCE_DIR) / "flightpaths" / flightpath);
  Environment env = compile_scene(path.scene);
  return {std::move(path), std::move(env)};
}

// ---------------------------------------------------------------------------------
// 1. Visibility and edges.

json visibility_study(const StudyOptions& o, const Sequence& fly_in, const Sequence& oil) {
  fmt::print("visibility ...\n");
  std::fflush(stdout);
  const int reference_n = o.quick ? 8 : 16;
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  json frames = json::array();
  struct Pick {
    const Sequence* seq;
    int frame;
  };
  std::vector<Pick> picks;
  if (o.quick) {
    picks = {{&fly_in, fly_in.path.frame_count}};
  } else {
    picks = {{&fly_in, 1},
             {&fly_in, (fly_in.path.frame_count + 1) / 2},
             {&fly_in, fly_in.path.frame_count},
             {&oil, 1}};
  }
  for (const Pick& p : picks) {
    FrameSpec spec = with_resolution(frame_spec(p.seq->path, p.seq->env, p.frame), w, h);
    const Environment& env = p.seq->env;
    const SceneTones tones = scene_tones(env, spec.conditions, false);
    const SampleTones sample{tones.face, static_cast<float>(spec.conditions.sky_tone),
                             spec.conditions.fog};
    const RayCaster caster(env);
    const ToneImage reference = caster.cast_supersampled(spec.camera, reference_n, &sample).tone;

    json variants = json::array();
    auto add = [&](const std::string& name, const std::string& family, double rays, double ms,
                   const ToneImage& image) {
      variants.push_back({{"name", name},
                          {"family", family},
                          {"rays_per_element", rays},
                          {"ms", ms},
                          {"error", difference_json(differ(image, reference))}});
    };
    {
      // Timed on one thread: the renderer draws a frame on one thread.
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      for (bool aa : {false, true}) {
        ScanResult r;
        const double ms = median_ms([&] { r = scan(env, tones, spec, aa); });
        add(aa ? "scan-line anti-aliased" : "scan-line point-sampled", "scan-line", 0, ms,
            r.tones.tone);
      }
      {
        // One ray per element through the packet path: face and distance, shaded and
        // fogged here as the supersampled reference shades its sub-samples.
        ToneImage shaded;
        const double ms = median_ms([&] {
          const Visibility seen = caster.cast(spec.camera);
          shaded = ToneImage(seen.face.width, seen.face.height, sample.sky_tone);
          for (std::size_t i = 0; i < shaded.size(); ++i) {
            const unsigned f = seen.face.pixels[i];
            if (f == no_face) continue;
            const double fog = fog_factor(seen.depth.pixels[i], sample.fog.half_distance);
            shaded.pixels[i] = static_cast<float>(sample.fog.tone +
                                                  (sample.face_tones[f] - sample.fog.tone) * fog);
          }
        });
        add("Embree 1 ray, packets", "Embree", 1, ms, shaded);
      }
      for (int n : {1, 2, 4}) {
        Supersampled s;
        const double ms = median_ms([&] { s = caster.cast_supersampled(spec.camera, n, &sample); });
        add(fmt::format("Embree {} ray{}, supersampled cast", n * n, n > 1 ? "s" : ""), "Embree",
            n * n, ms, s.tone);
      }
    }
    const double point_rmse = variants[0]["error"]["rmse"], aa_rmse = variants[1]["error"]["rmse"];
    const double ray1 = variants[3]["error"]["rmse"], ray16 = variants[5]["error"]["rmse"];
    check(aa_rmse < point_rmse,
          fmt::format("visibility {} frame {}: anti-aliased RMSE {:.3f} below point-sampled {:.3f}",
                      p.seq->path.name, p.frame, aa_rmse, point_rmse));
    check(ray16 < ray1,
          fmt::format("visibility {} frame {}: 16 rays RMSE {:.3f} below 1 ray {:.3f}",
                      p.seq->path.name, p.frame, ray16, ray1));
    frames.push_back({{"sequence", p.seq->path.name},
                      {"frame", p.frame},
                      {"width", w},
                      {"height", h},
                      {"reference_rays_per_element", reference_n * reference_n},
                      {"variants", variants}});
  }
  return frames;
}

// ---------------------------------------------------------------------------------
// 2. Transfer functions and their peers.

json transfer_study(const StudyOptions& o, const Sequence& fly_in) {
  fmt::print("transfer ...\n");
  std::fflush(stdout);
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  // The fly-in's own sensor: the seed's FLIR settings with its 8 % noise.
  const FrameSpec spec =
      with_resolution(frame_spec(fly_in.path, fly_in.env, (fly_in.path.frame_count + 1) / 2), w, h);
  ToneCache cache(fly_in.env);
  const ToneImage tone = render_frame(fly_in.env, spec, cache).tones.tone;
  const SensorFrame sframe = sensor_frame(spec);
  const ElementSize element = sframe.element;

  // The Gaussian whose support is the seed's 5 elements: 5 element widths of arc.
  TransferFunction gaussian{KernelKind::gaussian,
                            1,
                            1,
                            {1.0},
                            5 * element.horizontal_arcmin * 0.999,
                            5 * element.vertical_arcmin * 0.999};
  const TransferFunction seed{KernelKind::weights, 5, 5, seed_5x5_weights(), 0.0, 0.0};
  const TransferFunction uniform{KernelKind::uniform, 5, 5, {1.0}, 0.0, 0.0};
  const TransferFunction none{KernelKind::weights, 1, 1, {1.0}, 0.0, 0.0};
  const Kernel k_seed = make_kernel(seed, element), k_uniform = make_kernel(uniform, element),
               k_gauss = make_kernel(gaussian, element), k_none = make_kernel(none, element);
  check(k_gauss.width == 5 && k_gauss.height == 5,
        fmt::format("Gaussian support {}x{} is 5x5", k_gauss.width, k_gauss.height));

  // Frame 4 outputs with each transfer function: with the FLIR noise and without it.
  auto frame4 = [&](const TransferFunction& t, double noise, std::uint64_t seed_value) {
    SensorSettings s = spec.sensor;
    s.transfer = t;
    s.noise_percent = noise;
    SensorFrame f = sframe;
    f.seed = seed_value;
    return display_tones(run_frame4(tone, s, f));
  };
  const double noise = spec.sensor.noise_percent;
  const ToneImage seed_noisy = frame4(seed, noise, spec.seed),
                  seed_clean = frame4(seed, 0.0, spec.seed);
  const ToneImage gauss_noisy = frame4(gaussian, noise, spec.seed),
                  gauss_clean = frame4(gaussian, 0.0, spec.seed);
  const ToneImage other_draw = frame4(seed, noise, spec.seed + 1);

  cv::setNumThreads(1);
  const cv::Mat src(tone.height, tone.width, CV_32F, const_cast<float*>(tone.pixels.data()));
  auto to_tone = [](const cv::Mat& m) {
    ToneImage t(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y) std::copy_n(m.ptr<float>(y), m.cols, t.row(y));
    return t;
  };
  json variants = json::array();
  auto add = [&](const std::string& name, const std::string& family,
                 const std::optional<TransferFunction>& t, const Kernel& k,
                 const std::function<ToneImage()>& filter) {
    ToneImage filtered;
    double ms = 0.0;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      ms = median_ms([&] { filtered = filter(); }, std::max(repetitions, 5));
    }
    json v = {{"name", name},
              {"family", family},
              {"kernel", fmt::format("{}x{}", k.width, k.height)},
              {"ms", ms}};
    // A peer must compute what Frame 4 computes with the same kernel.
    const ImageDifference same = differ(filtered, convolve_direct(tone, k));
    v["difference_from_frame4_filter"] = same.max_difference;
    check(same.max_difference < 0.01,
          fmt::format("{}: differs from Frame 4's own filter by {}", name, same.max_difference));
    if (t) {
      v["versus_seed_5x5"] = difference_json(differ(frame4(*t, noise, spec.seed), seed_noisy));
      v["versus_seed_5x5_noise_free"] =
          difference_json(differ(frame4(*t, 0.0, spec.seed), seed_clean));
      v["versus_gaussian"] = difference_json(differ(frame4(*t, noise, spec.seed), gauss_noisy));
      v["versus_gaussian_noise_free"] =
          difference_json(differ(frame4(*t, 0.0, spec.seed), gauss_clean));
    }
    variants.push_back(v);
  };
  add("none", "aeoss", none, k_none, [&] { return convolve(tone, k_none); });
  add("seed 5x5 weights", "aeoss", seed, k_seed, [&] { return convolve(tone, k_seed); });
  add("uniform 5x5 separable", "aeoss", uniform, k_uniform,
      [&] { return convolve(tone, k_uniform); });
  add("uniform 5x5 direct", "aeoss", uniform, k_uniform,
      [&] { return convolve_direct(tone, k_uniform); });
  add("Gaussian 5x5 separable", "aeoss", gaussian, k_gauss,
      [&] { return convolve(tone, k_gauss); });
  add("Gaussian 5x5 direct", "aeoss", gaussian, k_gauss,
      [&] { return convolve_direct(tone, k_gauss); });
  {
    TransferFunction wide = gaussian;
    wide.gaussian_width_arcmin = wide.gaussian_height_arcmin =
        9 * element.horizontal_arcmin * 0.999;
    const Kernel k = make_kernel(wide, element);
    add(fmt::format("Gaussian {}x{} separable", k.width, k.height), "aeoss", wide, k,
        [&] { return convolve(tone, k); });
  }
  add("OpenCV filter2D seed 5x5", "OpenCV", std::nullopt, k_seed, [&] {
    const cv::Mat kernel(k_seed.height, k_seed.width, CV_32F,
                         const_cast<float*>(k_seed.weights.data()));
    cv::Mat dst;
    cv::filter2D(src, dst, CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    return to_tone(dst);
  });
  add("OpenCV sepFilter2D Gaussian 5x5", "OpenCV", std::nullopt, k_gauss, [&] {
    const cv::Mat row(1, k_gauss.width, CV_32F, const_cast<float*>(k_gauss.row.data()));
    const cv::Mat column(k_gauss.height, 1, CV_32F, const_cast<float*>(k_gauss.column.data()));
    cv::Mat dst;
    cv::sepFilter2D(src, dst, CV_32F, row, column, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    return to_tone(dst);
  });
  add("OpenImageIO convolve seed 5x5", "OpenImageIO", std::nullopt, k_seed,
      [&] { return oiio_convolve(tone, k_seed, 1); });

  const ImageDifference yardstick = differ(other_draw, seed_noisy);
  double uniform_vs_gauss = 0.0;
  for (const json& v : variants)
    if (v["name"] == "uniform 5x5 separable") uniform_vs_gauss = v["versus_gaussian"]["rmse"];
  check(yardstick.rmse > 0.0, "two noise draws differ");
  return {{"sequence", fly_in.path.name},
          {"frame", spec.frame},
          {"width", w},
          {"height", h},
          {"noise_percent", noise},
          {"element_arcmin", {element.horizontal_arcmin, element.vertical_arcmin}},
          {"noise_yardstick", difference_json(yardstick)},
          {"uniform_versus_gaussian_rmse", uniform_vs_gauss},
          {"variants", variants}};
}

// ---------------------------------------------------------------------------------
// 3. Model detail: the projected-size threshold over the fly-in.

json culling_study(const StudyOptions& o, const Sequence& fly_in) {
  fmt::print("culling ...\n");
  std::fflush(stdout);
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  const int step = o.quick ? 80 : 4;
  const std::vector<double> thresholds =
      o.quick ? std::vector<double>{0.0, 1.25, 4.0}
              : std::vector<double>{0.0, 0.5, 1.0, 1.25, 2.0, 4.0, 8.0};
  ToneCache cache(fly_in.env);
  FrameSpec probe = frame_spec(fly_in.path, fly_in.env, 1);
  sensor_preset("flir", probe.sensor);
  const Kernel k_seed = make_kernel(probe.sensor.transfer, element_size(probe.camera));
  json rows = json::array();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (int f = 1; f <= fly_in.path.frame_count; f += step) {
    const FrameSpec spec = with_resolution(frame_spec(fly_in.path, fly_in.env, f), w, h);
    const auto tones = cache.get(spec.conditions, spec.render.curvature);
    const ScanResult full = scan(fly_in.env, *tones, spec, true, 0.0);
    const ToneImage full_filtered = convolve(full.tones.tone, k_seed);
    json row = {
        {"frame", f}, {"range_m", glm::length(spec.camera.position)}, {"variants", json::array()}};
    for (double t : thresholds) {
      if (t == 0.0) {
        // Threshold 0 is the full model, the reference: timed, its error 0 by definition.
        const double ms = median_ms([&] { (void)scan(fly_in.env, *tones, spec, true, 0.0); });
        row["variants"].push_back({{"threshold_px", t},
                                   {"ms", ms},
                                   {"faces_kept", full.stats.kept},
                                   {"faces_dropped", full.stats.dropped},
                                   {"reference", true},
                                   {"rmse", 0.0},
                                   {"rmse_after_transfer", 0.0}});
        continue;
      }
      ScanResult r;
      const double ms = median_ms([&] { r = scan(fly_in.env, *tones, spec, true, t); });
      row["variants"].push_back(
          {{"threshold_px", t},
           {"ms", ms},
           {"faces_kept", r.stats.kept},
           {"faces_dropped", r.stats.dropped},
           {"rmse", differ(r.tones.tone, full.tones.tone).rmse},
           {"rmse_after_transfer", differ(convolve(r.tones.tone, k_seed), full_filtered).rmse}});
    }
    check(row["variants"].back()["faces_kept"] <= row["variants"].front()["faces_kept"],
          fmt::format("culling frame {}: a higher threshold keeps no more faces", f));
    rows.push_back(row);
  }
  return {{"sequence", fly_in.path.name},
          {"width", w},
          {"height", h},
          {"thresholds_px", thresholds},
          {"frames", rows}};
}

// ---------------------------------------------------------------------------------
// 4. Fog per element against per-span linear; curvature against facets.

json fog_study(const StudyOptions& o, const Sequence& fly_in) {
  fmt::print("fog ...\n");
  std::fflush(stdout);
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  const int step = o.quick ? 200 : 30;
  ToneCache cache(fly_in.env);
  json rows = json::array();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (int f = 1; f <= fly_in.path.frame_count; f += step) {
    const FrameSpec spec = with_resolution(frame_spec(fly_in.path, fly_in.env, f), w, h);
    const auto tones = cache.get(spec.conditions, spec.render.curvature);
    ScanResult exact, linear;
    const double exact_ms =
        median_ms([&] { exact = scan(fly_in.env, *tones, spec, true, 0.0, FogMode::exact); });
    const double linear_ms = median_ms(
        [&] { linear = scan(fly_in.env, *tones, spec, true, 0.0, FogMode::per_span_linear); });
    const ImageDifference d = differ(linear.tones.tone, exact.tones.tone);
    rows.push_back({{"frame", f},
                    {"half_distance_m", spec.conditions.fog.half_distance},
                    {"exact_ms", exact_ms},
                    {"per_span_linear_ms", linear_ms},
                    {"error", difference_json(d)}});
  }
  return {{"sequence", fly_in.path.name}, {"width", w}, {"height", h}, {"frames", rows}};
}

/// Flat ground and one storage tank of the oil-storage area's size (30 m across, 14 m
/// high) with `facets` wall faces carrying vertex normals.
Environment tank_scene(int facets) {
  Environment env;
  env.objects.push_back({"ground", {}, Layer::terrain});
  {
    SolidBuilder out(env, 0, {}, "ground");
    out.add_face(
        {dvec3(-400, -400, 0), dvec3(400, -400, 0), dvec3(400, 400, 0), dvec3(-400, 400, 0)},
        FourTones{120, 90, 70, 60});
    finish_object(env, 0);
  }
  env.objects.push_back({"tank", {}, Layer::solid});
  {
    SolidBuilder out(env, 1, {}, "tank");
    const dvec2 radial(1.0, 0.0);
    add_revolution(out, Placement{}, dvec3(0.0), {0, 0, 1}, {1, 0, 0},
                   {{15.0, 0.0, radial}, {15.0, 14.0, radial}}, facets, 0.0,
                   {FourTones{200, 60, 100, 90}}, FourTones{210, 150, 60, 50});
    finish_object(env, 1);
  }
  return env;
}

json curvature_study(const StudyOptions& o) {
  fmt::print("curvature ...\n");
  std::fflush(stdout);
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  FrameSpec spec;
  spec.camera.position = dvec3(-60.0, -110.0, 35.0);
  const dvec3 at(0.0, 0.0, 7.0);
  const dvec3 u = glm::normalize(at - spec.camera.position);
  const dvec3 v = glm::normalize(glm::cross(u, dvec3(0, 0, 1)));
  spec.camera.axes = dmat3(u, v, glm::cross(v, u));
  set_raster(spec.camera, 20.0 * degrees / 2, w, h, 0.5);
  // Light from the south-east, low, so the wall's shading runs round the tank.
  spec.conditions.illumination = glm::normalize(dvec3(0.6, -0.5, 0.4));
  spec.conditions.fog = {150.0, 1e9};
  spec.conditions.sky_tone = 150.0;

  const Environment reference_env = tank_scene(256);
  const ToneImage reference =
      scan(reference_env, scene_tones(reference_env, spec.conditions, true), spec, true).tones.tone;
  json rows = json::array();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<int> facet_counts =
      o.quick ? std::vector<int>{8, 64}
              : std::vector<int>{6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 256};
  for (int facets : facet_counts) {
    const Environment env = tank_scene(facets);
    for (bool curvature : {true, false}) {
      const SceneTones tones = scene_tones(env, spec.conditions, curvature);
      ScanResult r;
      const double ms = median_ms([&] { r = scan(env, tones, spec, true); });
      rows.push_back({{"facets", facets},
                      {"curvature", curvature},
                      {"faces", env.faces.size()},
                      {"ms", ms},
                      {"error", difference_json(differ(r.tones.tone, reference))}});
    }
  }
  // With vertex normals the shading is the smooth cylinder's: fewer facets for the same error.
  check(
      rows[0]["error"]["rmse"] < rows[1]["error"]["rmse"],
      "curvature: vertex normals bring a coarse tank nearer the smooth reference than flat facets");
  return {{"width", w},
          {"height", h},
          {"reference", "256 facets with vertex normals"},
          {"variants", rows}};
}

// ---------------------------------------------------------------------------------
// 5. Scaling.

/// A generated city: an n × n grid of box buildings 20 m square on 30 m centres with
/// heights 8–38 m (a fixed pattern), on one ground face, with the priority tree the
/// Object Compiler builds. 6 n² + 1 faces.
Environment city_blocks(int n) {
  Environment env;
  env.objects.push_back({"ground", {}, Layer::terrain});
  const double half = n * 15.0 + 100.0;
  {
    SolidBuilder out(env, 0, {}, "ground");
    out.add_face({dvec3(-half, -half, 0), dvec3(half, -half, 0), dvec3(half, half, 0),
                  dvec3(-half, half, 0)},
                 FourTones{120, 90, 70, 60});
    finish_object(env, 0);
  }
  const FourTones roof{230, 150, 40, 35}, walls{140, 100, 160, 150};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto id = static_cast<std::uint32_t>(env.objects.size());
      env.objects.push_back({fmt::format("b{}_{}", i, j), {}, Layer::solid});
      SolidBuilder out(env, id, {}, "building");
      const double top = 8.0 + ((i * 7 + j * 13) % 11) * 3.0;
      add_box(out, Placement{dvec3((i - n / 2.0) * 30.0, (j - n / 2.0) * 30.0, 0.0), 0.0}, 20, 20,
              0, top, roof, walls);
      finish_object(env, id);
    }
  build_priority(env);
  return env;
}

/// Cameras over the city, looking down at 35° across it from its south-west corner,
/// slightly apart so that concurrent frames are different frames.
FrameSpec city_view(int n, int frame, int w, int h) {
  FrameSpec spec;
  const double extent = n * 30.0;
  spec.camera.position =
      dvec3(-0.6 * extent - 100.0 + frame, -0.6 * extent - 100.0, 0.55 * extent + 60.0);
  const dvec3 u = glm::normalize(dvec3(0.0, 0.0, 0.0) - spec.camera.position);
  const dvec3 v = glm::normalize(glm::cross(u, dvec3(0, 0, 1)));
  spec.camera.axes = dmat3(u, v, glm::cross(v, u));
  set_raster(spec.camera, 50.0 * degrees / 2, w, h, 1.0);
  spec.conditions.illumination = glm::normalize(dvec3(0.5, -0.4, 0.7));
  spec.conditions.fog = {170.0, 20000.0};
  spec.conditions.sky_tone = 170.0;
  sensor_preset("flir", spec.sensor);
  return spec;
}

/// Milliseconds per frame of `render(i)` over `frames` frames run concurrently on `threads`.
double per_frame_ms(int threads, int frames, const std::function<void(int)>& render) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return median_ms([&] { tbb::parallel_for(0, frames, [&](int i) { render(i); }); }) / frames;
}

json scaling_study(const StudyOptions& o, const Sequence& fly_in) {
  fmt::print("scaling ...\n");
  std::fflush(stdout);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const std::vector<int> thread_counts = cores >= 2 ? std::vector<int>{1, 2} : std::vector<int>{1};
  json faces = json::array();
  const std::vector<int> sides =
      o.quick ? std::vector<int>{13, 41} : std::vector<int>{13, 23, 41, 71, 129, 224, 409};
  for (int n : sides) {
    const double build_start = now_ms();
    const Environment env = city_blocks(n);
    const double build_ms = now_ms() - build_start;
    fmt::print("  city {}x{}: {} faces, built in {:.0f} ms\n", n, n, env.faces.size(), build_ms);
    const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
    const SceneTones tones = scene_tones(env, city_view(n, 0, w, h).conditions, true);
    json row = {{"faces", env.faces.size()}, {"build_ms", build_ms}, {"width", w}, {"height", h}};
    ViewStats stats;
    for (int threads : thread_counts) {
      const int frames = 2;
      row[fmt::format("scan_ms_{}_threads", threads)] = per_frame_ms(threads, frames, [&](int i) {
        const ScanResult r = scan(env, tones, city_view(n, i, w, h), true);
        if (i == 0) stats = r.stats;
      });
    }
    row["faces_kept"] = stats.kept;
    {
      // Like with like on one thread: point-sampled visibility alone (Frames 2 + 3 to
      // face ids and depths, no tones, no fog) against one Embree ray per element, with
      // the cross-check's caster and with plain packets; the anti-aliased tone image
      // (scan_ms_1_threads: Frames 2 + 3 with tones and fog) against Embree at 4×4
      // rays per element with the sub-samples' fogged tones.
      const FrameSpec spec = city_view(n, 0, w, h);
      const RayCaster caster(env);
      const PacketCaster plain(env);
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      row["point_visibility_ms_1_thread"] = median_ms([&] {
        const VisibleFrame v = render_visible(env, tones, spec.camera, {}, false, true);
        FaceIdImage face;
        DepthImage depth;
        point_visibility(v.vas, v.view, spec.camera, face, depth);
      });
      row["embree_ms_1_thread"] = median_ms([&] { (void)caster.cast(spec.camera); });
      FaceIdImage face;
      DepthImage depth;
      row["embree_plain_ms_1_thread"] = median_ms([&] { plain.cast(spec.camera, face, depth); });
      const SampleTones sample{face_tones(env, spec.conditions),
                               static_cast<float>(spec.conditions.sky_tone), spec.conditions.fog};
      row["embree_4x4_tone_ms_1_thread"] =
          median_ms([&] { (void)caster.cast_supersampled(spec.camera, 4, &sample); });
    }
    faces.push_back(row);
  }

  json pixels = json::array();
  using Size = std::pair<int, int>;
  const std::vector<Size> sizes = o.quick
                                      ? std::vector<Size>{{160, 120}, {320, 240}}
                                      : std::vector<Size>{{320, 240},   {640, 480},   {1280, 720},
                                                          {1920, 1080}, {2560, 1440}, {3840, 2160}};
  ToneCache cache(fly_in.env);
  const int middle = (fly_in.path.frame_count + 1) / 2;
  for (const auto& [w, h] : sizes) {
    json row = {{"width", w}, {"height", h}, {"pixels", w * h}};
    for (int threads : thread_counts) {
      const int frames = 2;
      row[fmt::format("frame_ms_{}_threads", threads)] = per_frame_ms(threads, frames, [&](int i) {
        FrameSpec spec = with_resolution(frame_spec(fly_in.path, fly_in.env, middle + i), w, h);
        sensor_preset("flir", spec.sensor);
        (void)render_frame(fly_in.env, spec, cache);
      });
    }
    pixels.push_back(row);
  }
  // Times are reported, not asserted: on a shared machine no ordering of two timings
  // is guaranteed, and performance is judged from the charts and the benchmarks.
  return {{"faces", faces}, {"pixels", pixels}, {"threads", thread_counts}, {"cores", cores}};
}

// ---------------------------------------------------------------------------------
// 7. Terrain levels of detail.

/// A rough height field of points × points at 10 m spacing about the origin: two broad
/// hill systems (200 m at 8 km, 80 m at 3 km) and ten octaves of ridged noise from 6 km
/// down to 12 m, amplitude 0.026 · wavelength^0.8 metres (fixed phases): slopes of about
/// 0.1 per octave at the finest, so that every level has error to show.
HeightField rough_terrain(int points) {
  HeightField f;
  f.spacing = 10.0;
  f.columns = f.rows = points;
  f.west = f.south = -0.5 * (points - 1) * f.spacing;
  struct Octave {
    double kx, ky, phase, amplitude;
  };
  std::vector<Octave> octaves;
  std::uint32_t seed = 12345u;
  auto next = [&] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
  };
  for (int k = 0; k < 10; ++k) {
    const double wavelength = 6000.0 / std::pow(2.0, k);
    const double angle = next() * 6.283185307179586;
    const double w = 6.283185307179586 / wavelength;
    octaves.push_back({w * std::cos(angle), w * std::sin(angle), next() * 6.283185307179586,
                       0.026 * std::pow(wavelength, 0.8)});
  }
  f.heights.resize(static_cast<std::size_t>(points) * static_cast<std::size_t>(points));
  for (int j = 0; j < points; ++j)
    for (int i = 0; i < points; ++i) {
      const double x = f.west + i * f.spacing, y = f.south + j * f.spacing;
      double h = 200.0 * std::sin(x / 1273.0) * std::cos(y / 1100.0) +
                 80.0 * std::sin(x / 477.0 + 1.0) * std::sin(y / 520.0);
      for (const Octave& o : octaves)
        h += o.amplitude * std::abs(std::sin(o.kx * x + o.ky * y + o.phase));
      f.heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(points) +
                static_cast<std::size_t>(i)] = h;
    }
  return f;
}

/// A scene of the terrain alone with levels, as the Object Compiler makes it.
Environment levelled_terrain(HeightField f, double error_px) {
  Environment env;
  TerrainTones tones;
  tones.tones = FourTones{120, 90, 70, 60};
  tones.steep_slope = 25.0;
  tones.steep_tones = FourTones{150, 105, 60, 50};
  auto levels = std::make_shared<TerrainLevels>(build_terrain_levels(f, tones, error_px));
  env.terrain = std::move(f);
  append_terrain_levels(env, std::move(levels), {});
  build_priority(env);
  return env;
}

/// Frame k of n of a low pass over the terrain: 100 m above the ground under the sensor,
/// northward along the middle, 8° down, 40°×30°, from 40 % of the way south of the
/// centre to 30 % north of it.
FrameSpec low_pass(const Environment& env, int k, int n, int w, int h) {
  const HeightField& f = env.terrain;
  const double extent = (f.rows - 1) * f.spacing;
  FrameSpec spec;
  const double y = -0.4 * extent + 0.7 * extent * k / std::max(1, n - 1);
  spec.camera.position = dvec3(0.0, y, f.height_at(0.0, y) + 100.0);
  const double down = 8.0 * degrees;
  const dvec3 u(0.0, std::cos(down), -std::sin(down));
  const dvec3 v(1.0, 0.0, 0.0);
  spec.camera.axes = dmat3(u, v, glm::cross(v, u));
  set_raster(spec.camera, 20.0 * degrees, w, h, 1.0);
  spec.conditions.illumination = glm::normalize(dvec3(0.5, -0.4, 0.7));
  spec.conditions.fog = {165.0, 6000.0};
  spec.conditions.sky_tone = 165.0;
  return spec;
}

/// Per column, the first row from the top that is not sky; the largest difference
/// between two frames (elements).
int skyline_shift(const FaceIdImage& a, const FaceIdImage& b) {
  int worst = 0;
  for (int x = 0; x < a.width; ++x) {
    auto top = [&](const FaceIdImage& img) {
      for (int y = 0; y < img.height; ++y)
        if (img.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                       static_cast<std::size_t>(x)] != no_face)
          return y;
      return img.height;
    };
    worst = std::max(worst, std::abs(top(a) - top(b)));
  }
  return worst;
}

json terrain_study(const StudyOptions& o) {
  fmt::print("terrain ...\n");
  std::fflush(stdout);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const int w = o.quick ? 160 : 640, h = o.quick ? 120 : 480;
  const int frames = o.quick ? 2 : 5;
  // Grid sizes in points per side: 0.1, 0.3, 1, 3 and 11 M cells.
  const std::vector<int> sides =
      o.quick ? std::vector<int>{101, 201} : std::vector<int>{317, 548, 1001, 1733, 3334};
  const int full_up_to = o.quick ? 201 : 548;  // the full grid drawn beside the levels
  json sizes = json::array();
  for (int side : sides) {
    HeightField f = rough_terrain(side);
    const double t0 = now_ms();
    Environment env = levelled_terrain(std::move(f), 0.5);
    const double build_ms = now_ms() - t0;
    const std::size_t cells =
        static_cast<std::size_t>(side - 1) * static_cast<std::size_t>(side - 1);
    fmt::print("  {} cells: levels built in {:.0f} ms\n", cells, build_ms);
    double terrain_ms = 0, aa_ms = 0, point_ms = 0, full_aa_ms = 0, plain_ms = 0, faces = 0,
           drawn = 0;
    Environment frame = env;
    std::optional<Environment> full;
    if (side <= full_up_to) {
      full = env;
      replace_terrain_faces(
          *full, uniform_selection(*env.levels,
                                   std::vector<std::uint8_t>(env.levels->coarsest.size(), 0)));
    }
    for (int k = 0; k < frames; ++k) {
      const FrameSpec spec = low_pass(env, k, frames, w, h);
      terrain_ms += median_ms(
          [&] { replace_terrain_faces(frame, select_terrain_blocks(frame, spec.camera)); });
      const SceneTones tones = scene_tones(frame, spec.conditions);
      ScanResult r;
      aa_ms += median_ms([&] { r = scan(frame, tones, spec, true); });
      point_ms += median_ms([&] { (void)scan(frame, tones, spec, false); });
      faces += static_cast<double>(frame.faces.size());
      drawn += r.stats.kept;
      const PacketCaster plain(frame);
      FaceIdImage face;
      DepthImage depth;
      plain_ms += median_ms([&] { plain.cast(spec.camera, face, depth); });
      if (full) {
        const SceneTones full_tones = scene_tones(*full, spec.conditions);
        full_aa_ms += median_ms([&] { (void)scan(*full, full_tones, spec, true); });
      }
    }
    json row = {{"cells", cells},
                {"build_ms", build_ms},
                {"frame_terrain_ms", terrain_ms / frames},
                {"frames23_ms", aa_ms / frames},
                {"frames23_point_ms", point_ms / frames},
                {"embree_plain_ms", plain_ms / frames},
                {"terrain_faces", faces / frames},
                {"faces_drawn", drawn / frames}};
    if (full) {
      row["full_grid_frames23_ms"] = full_aa_ms / frames;
      row["full_grid_faces"] = full->faces.size();
    }
    sizes.push_back(row);
  }

  // Accuracy against error_px on the 0.3 M grid (0.04 M with --quick).
  Environment base = levelled_terrain(rough_terrain(o.quick ? 201 : 548), 0.5);
  Environment full = base;
  replace_terrain_faces(
      full,
      uniform_selection(*base.levels, std::vector<std::uint8_t>(base.levels->coarsest.size(), 0)));
  const int pass = o.quick ? 3 : 12;
  std::vector<ToneFrame> reference;
  for (int k = 0; k < pass; ++k) {
    const FrameSpec spec = low_pass(base, k, pass, w, h);
    reference.push_back(scan(full, scene_tones(full, spec.conditions), spec, true).tones);
  }
  json sweep = json::array();
  for (const double px : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
    Environment env = base;
    auto levels = std::make_shared<TerrainLevels>(*base.levels);
    levels->error_px = px;
    env.levels = levels;
    double worst_rmse = 0, sum_rmse = 0, ms = 0, faces = 0, pop_rmse = 0, pop_max = 0;
    int shift = 0;
    TerrainSelection previous;
    for (int k = 0; k < pass; ++k) {
      const FrameSpec spec = low_pass(env, k, pass, w, h);
      const TerrainSelection chosen = select_terrain_blocks(env, spec.camera);
      replace_terrain_faces(env, chosen);
      const SceneTones tones = scene_tones(env, spec.conditions);
      ScanResult r;
      ms += median_ms([&] { r = scan(env, tones, spec, true); });
      faces += r.stats.kept;
      const ImageDifference d = differ(r.tones.tone, reference[static_cast<std::size_t>(k)].tone);
      worst_rmse = std::max(worst_rmse, d.rmse);
      sum_rmse += d.rmse;
      shift =
          std::max(shift, skyline_shift(r.tones.face, reference[static_cast<std::size_t>(k)].face));
      if (!previous.empty()) {
        // The same view with the previous frame's levels: the change levels alone make.
        replace_terrain_faces(env, previous);
        const ToneFrame before = scan(env, scene_tones(env, spec.conditions), spec, true).tones;
        const ImageDifference pop = differ(r.tones.tone, before.tone);
        pop_rmse = std::max(pop_rmse, pop.rmse);
        pop_max = std::max(pop_max, pop.max_difference);
      }
      previous = chosen;
    }
    sweep.push_back({{"error_px", px},
                     {"frames23_ms", ms / pass},
                     {"faces_drawn", faces / pass},
                     {"rmse_mean", sum_rmse / pass},
                     {"rmse_worst", worst_rmse},
                     {"skyline_shift_px", shift},
                     {"pop_rmse_worst", pop_rmse},
                     {"pop_max_difference", pop_max}});
  }
  // What must hold anywhere: a larger error allowance never draws more faces.
  for (std::size_t i = 1; i < sweep.size(); ++i)
    check(sweep[i]["faces_drawn"].get<double>() <= sweep[i - 1]["faces_drawn"].get<double>(),
          "terrain: a larger error_px draws no more faces");
  return {{"sizes", sizes},
          {"sweep", sweep},
          {"sweep_cells", static_cast<std::size_t>(full.terrain.columns - 1) *
                              static_cast<std::size_t>(full.terrain.rows - 1)},
          {"full_grid_faces", full.faces.size()},
          {"width", w},
          {"height", h},
          {"frames", frames},
          {"pass_frames", pass}};
}

/// The 1-, 5- and 15-minute load averages (/proc/loadavg); empty where unreadable.
json load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return json::array();
  return json::array({a, b, c});
}

std::string machine_name() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  aeoss::keep_freed_frame_buffers();  // as the aeoss command does
  StudyOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      o.quick = true;
    } else if (a == "--out" && i + 1 < argc) {
      o.out = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      o.only = argv[++i];
    } else if (a == "--repetitions" && i + 1 < argc) {
      o.repetitions = std::max(1, std::atoi(argv[++i]));
    } else {
      fmt::print(stderr,
                 "usage: aeoss_study [--out DIR] [--quick] [--repetitions N] [--only SECTION]\n");
      return 2;
    }
  }
  repetitions = o.quick ? 1 : o.repetitions;
  const double start = now_ms();
  const std::time_t t = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));

  const Sequence fly_in = load("missile-complex-fly-in.toml");
  const Sequence oil = load("oil-storage-orbit-dusk.toml");
  json results = {
      {"machine", {{"cpu", machine_name()}, {"cores", std::thread::hardware_concurrency()}}},
      {"date", date},
      {"quick", o.quick},
      {"repetitions", repetitions}};
  // Each section with the load averages before and after it: what else ran on the
  // machine is measured, not assumed.
  auto section = [&](const char* name, const std::function<json()>& run) {
    if (!o.only.empty() && o.only != name) return;
    const json before = load_average();
    const double t0 = now_ms();
    results[name] = run();
    results["load"][name] = {
        {"before", before}, {"after", load_average()}, {"seconds", (now_ms() - t0) / 1000.0}};
    fmt::print("  ({:.0f} s)\n", (now_ms() - start) / 1000.0);
  };
  section("visibility", [&] { return visibility_study(o, fly_in, oil); });
  section("transfer", [&] { return transfer_study(o, fly_in); });
  section("culling", [&] { return culling_study(o, fly_in); });
  section("fog", [&] { return fog_study(o, fly_in); });
  section("curvature", [&] { return curvature_study(o); });
  section("scaling", [&] { return scaling_study(o, fly_in); });
  section("terrain", [&] { return terrain_study(o); });
  results["seconds"] = (now_ms() - start) / 1000.0;
  results["failed_checks"] = failures;

  fs::create_directories(o.out);
  std::ofstream(o.out / "results.json") << results.dump(2) << "\n";
  fmt::print("wrote {} in {:.0f} s\n", (o.out / "results.json").string(),
             (now_ms() - start) / 1000.0);
  return failures.empty() ? 0 : 1;
}
