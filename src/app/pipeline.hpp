#pragma once
/// One frame through the whole pipeline, stage by stage, and the frame selections a
/// command line gives.
#include <optional>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "scan/scan.hpp"
#include "sensor/sensor.hpp"
#include "view/view.hpp"

namespace aeoss {

struct StageTimes {
  double illuminate_ms = 0, view_ms = 0, scan_ms = 0, sensor_ms = 0;
  double coverage_ms = 0;  ///< the objects' coverage, when asked for (part of the truth's cost)
};

struct RenderedFrame {
  ToneFrame tones;  ///< Frame 3's output: tone, depth, face id, coverage
  /// The face seen through each element's centre (point-sampled visibility), for the
  /// cross-check; in point-sampled renders the same as `tones.face`. Empty (0 × 0)
  /// unless `render_frame` was asked for visibility.
  FaceIdImage visible;
  DepthImage visible_depth;  ///< distances of `visible`
  DisplayImage display;      ///< Frame 4's output
  ViewStats stats;
  StageTimes times;
};

/// Illumination → Frame 2 → Frame 3 → Frame 4 for one frame. `tones` caches the
/// illumination across frames (computed again only when its conditions change);
/// `visibility` asks for the point-sampled face ids and depths (`visible`; rendered again
/// point sampled when the render is anti-aliased);
/// `auto_range` is the smoothed tone range for automatic gain (see
/// sensor/auto_gain.hpp) — without it a frame with automatic gain uses its own range;
/// `coverage`, when given, receives the anti-aliased coverage of each Environment
/// object summed over the frame (analysis/truth.hpp's `part_coverage`).
RenderedFrame render_frame(const Environment& env, const FrameSpec& spec, ToneCache& tones,
                           bool visibility = false,
                           const std::optional<ToneRange>& auto_range = std::nullopt,
                           std::vector<double>* coverage = nullptr);
RenderedFrame render_frame(const Environment& env, const FrameSpec& spec,
                           const std::optional<ToneRange>& auto_range = std::nullopt);

/// The view options a frame's settings ask for: the projected-size threshold defaults
/// to a quarter of the transfer function's width (a detail that small is blurred away).
ViewOptions view_options(const FrameSpec& spec);

/// The flight path's scene, compiled (`compile_scene`); a scene file that cannot be
/// opened is an `InputError` at the flight file's `sequence.scene`.
Environment compile_flight_scene(const FlightPath& path);

/// Parses a frame selection in the render-farm syntax: `1-100`, `1-100x5` (every 5th),
/// `7,9,20-30`, or `all`; frames beyond `frame_count` are an error. Returns sorted,
/// distinct 1-based frame numbers. Throws std::invalid_argument with the reason.
std::vector<int> parse_frame_selection(const std::string& text, int frame_count);

/// The frames a `--frames` option selects; a bad selection is an `InputError` naming
/// the option, so that every verb reports it the same way.
std::vector<int> select_frames(const std::string& option, int frame_count);

}  // namespace aeoss
