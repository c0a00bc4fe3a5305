#pragma once
/// One frame through the whole pipeline, stage by stage, and the frame selections a
/// command line gives.
#include <optional>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "scan/scan.hpp"
#include "sensor/sensor.hpp"
#include "view/view.hpp"

namespace aeoss {

struct StageTimes {
  double illuminate_ms = 0, view_ms = 0, scan_ms = 0, sensor_ms = 0;
};

struct RenderedFrame {
  ToneFrame tones;       ///< Frame 3's output: tone, depth, face id
  DisplayImage display;  ///< Frame 4's output
  ViewStats stats;
  StageTimes times;
};

/// Illumination → Frame 2 → Frame 3 → Frame 4 for one frame. `auto_range` is the
/// smoothed tone range for automatic gain (see sensor/auto_gain.hpp); without it a
/// frame with automatic gain uses its own range.
RenderedFrame render_frame(const Environment& env, const FrameSpec& spec,
                           const std::optional<ToneRange>& auto_range = std::nullopt);

/// Parses a frame selection in the render-farm syntax: `1-100`, `1-100x5` (every 5th),
/// `7,9,20-30`, or `all`; frames beyond `frame_count` are an error. Returns sorted,
/// distinct 1-based frame numbers. Throws std::invalid_argument with the reason.
std::vector<int> parse_frame_selection(const std::string& text, int frame_count);

}  // namespace aeoss
