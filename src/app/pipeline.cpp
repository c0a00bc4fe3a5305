#include "app/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "analysis/truth.hpp"
#include "core/error.hpp"
#include "scene/scene.hpp"

namespace aeoss {

namespace {
double since_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}
}  // namespace

Environment compile_flight_scene(const FlightPath& path) {
  if (std::error_code ec; !std::filesystem::is_regular_file(path.scene, ec))
    throw InputError(path.scene_where, "sequence.scene",
                     "cannot open scene file " + path.scene.string());
  return compile_scene(path.scene);
}

ViewOptions view_options(const FrameSpec& spec) {
  ViewOptions o;
  const TransferFunction& t = spec.sensor.transfer;
  const double kernel_width = t.kind == KernelKind::gaussian ? 1.0 : std::max(t.width, t.height);
  o.min_object_pixels =
      spec.render.min_object_pixels >= 0.0 ? spec.render.min_object_pixels : kernel_width / 4.0;
  o.resolve_depth = spec.render.resolve_depth;
  o.priority_tree = spec.render.priority_tree;
  return o;
}

RenderedFrame render_frame(const Environment& env, const FrameSpec& spec, ToneCache& cache,
                           bool visibility, const std::optional<ToneRange>& auto_range,
                           std::vector<double>* coverage) {
  using clock = std::chrono::steady_clock;
  RenderedFrame out;
  auto t = clock::now();
  // DATBAS: a tone per face (and per corner of curved faces) under this frame's light.
  const std::shared_ptr<const SceneTones> tones = cache.get(spec.conditions, spec.render.curvature);
  out.times.illuminate_ms = since_ms(t);

  t = clock::now();
  // Frames 2 and 3 together, in priority order: each step projected (station point
  // coordinates, clipped, to pixels), then scanned into the Video Assembler, so that
  // what the nearer steps close is never projected. `view_ms` holds both.
  const VisibleFrame visible = render_visible(env, *tones, spec.camera, view_options(spec),
                                              spec.render.antialias, spec.render.occlusion_culling);
  const View& view = visible.view;
  out.stats = view.stats;
  out.times.view_ms = since_ms(t);

  t = clock::now();
  // Tone, depth and face id per element from the spans, with fog.
  out.tones = expand(visible.vas, view, spec.camera, spec.conditions, spec.render.fog);
  out.times.scan_ms = since_ms(t);
  if (coverage) {
    t = clock::now();
    *coverage = part_coverage(visible.vas, view, env.objects.size());
    out.times.coverage_ms = since_ms(t);
  }
  if (visibility && spec.render.antialias) {
    // The cross-check compares point samples: the same frame point sampled.
    const VisibleFrame points = render_visible(env, *tones, spec.camera, view_options(spec), false,
                                               spec.render.occlusion_culling);
    point_visibility(points.vas, points.view, spec.camera, out.visible, out.visible_depth);
  } else if (visibility) {
    out.visible = out.tones.face;
    out.visible_depth = out.tones.depth;
  }

  t = clock::now();
  // Frame 4: transfer function, sensitivity pattern, noise, gain/brightness, bits.
  SensorFrame sensor = sensor_frame(spec);
  sensor.auto_range = auto_range;
  out.display = run_frame4(out.tones.tone, spec.sensor, sensor);
  out.times.sensor_ms = since_ms(t);
  return out;
}

RenderedFrame render_frame(const Environment& env, const FrameSpec& spec,
                           const std::optional<ToneRange>& auto_range) {
  ToneCache cache(env);
  return render_frame(env, spec, cache, false, auto_range);
}

std::vector<int> parse_frame_selection(const std::string& text, int frame_count) {
  std::set<int> frames;
  if (text == "all" || text.empty()) {
    for (int f = 1; f <= frame_count; ++f) frames.insert(f);
    return {frames.begin(), frames.end()};
  }
  // Digits only: no sign, no spaces (std::stoi would take "+1" and " 1").
  auto digits = [](const std::string& s, int& v) {
    v = 0;
    if (s.empty() || s.size() > 9) return false;
    for (char c : s) {
      if (c < '0' || c > '9') return false;
      v = v * 10 + (c - '0');
    }
    return true;
  };
  auto number = [&](const std::string& s) {
    int v = 0;
    if (!digits(s, v) || v < 1)
      throw std::invalid_argument("\"" + s + "\" is not a frame number (1 or more)");
    if (v > frame_count)
      throw std::invalid_argument("frame " + s + " is beyond the sequence's " +
                                  std::to_string(frame_count) + " frames");
    return v;
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string part = text.substr(start, comma - start);
    int step = 1;
    if (const auto x = part.find('x'); x != std::string::npos) {
      const std::string s = part.substr(x + 1);
      if (!digits(s, step) || step < 1)
        throw std::invalid_argument("\"" + s + "\" is not a step (1 or more)");
      part = part.substr(0, x);
    }
    if (const auto dash = part.find('-'); dash != std::string::npos) {
      const int a = number(part.substr(0, dash)), b = number(part.substr(dash + 1));
      if (b < a) throw std::invalid_argument("range " + part + " runs backwards");
      for (long long f = a; f <= b; f += step) frames.insert(static_cast<int>(f));
    } else {
      frames.insert(number(part));
    }
    start = comma + 1;
  }
  return {frames.begin(), frames.end()};
}

std::vector<int> select_frames(const std::string& option, int frame_count) {
  try {
    return parse_frame_selection(option, frame_count);
  } catch (const std::invalid_argument& e) {
    throw InputError({"--frames"}, option, e.what());
  }
}

}  // namespace aeoss
