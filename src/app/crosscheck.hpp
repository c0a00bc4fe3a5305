#pragma once
/// `aeoss crosscheck FLIGHTPATH`: the scan-line renderer's visibility against Embree's,
/// frame by frame, into `<out>/<sequence>/crosscheck.csv` and `crosscheck.json`.
///
/// Each selected frame is rendered by the pipeline (render_frame: its Frame 3 face-id
/// and depth images) and cast by Embree, one ray per element centre; the two are
/// compared by `compare_visibility` (raycast/visibility_compare.hpp, where the classes are
/// defined). Figures use the names `agreement` (fraction of elements whose face ids
/// agree), `edge_disagreement` and `interior_disagreement` (element counts).
///
/// crosscheck.csv, one row per frame in frame order, columns
///     frame,agreement,edge_disagreement,interior_disagreement,scan_ms,embree_ms,
///     scan_line_wrong,ray_casting_wrong,coplanar,pairs
/// where `scan_ms` is Frames 2+3 (view and scan: the scan-line visibility), `embree_ms`
/// the ray cast, and `pairs` the object pairs responsible, most interior disagreement
/// first, as `scan-object>ray-object:interior:coplanar:edge` joined by `;` (at most
/// eight; "sky" where nothing is seen). crosscheck.json holds the sequence's totals,
/// lowest and median agreement, median times, every pair over the sequence, the
/// `--fail-below` verdict and the same figures per frame. With `--diff-images`, a
/// false-colour picture per frame, `crosscheck_0001.png` … (visibility_compare.hpp: false_colour).
///
/// Everything but the `*_ms` times is the same for any thread count and frame split.
/// Frames are cross-checked concurrently, so the times are wall-clock under load; use
/// `--threads 1` for times that compare the methods one against the other.
///
/// With `--flicker N`, also temporal stability over the selected frames in order
/// (raycast/flicker.hpp; with `--frames 1-100x5` the pairs are 5 frames apart): of the
/// scan-line tone image (Frame 3's output, before the sensor), of ray casting at 1 ray
/// and at N×N rays per element, each against the ray-cast reference at R×R rays per
/// element (`--flicker-reference R`, default 12, more than N). In the JSON as
/// `flicker.{scan_line,scan_line_point,ray,supersampled}.{flicker,blink_fraction,blinks,static_elements}`
/// (`scan_line`: the flight path's render settings, anti-aliased by default; `scan_line_point`:
/// point sampled).
///
/// With `--antialiased`, each frame's anti-aliased output is also checked against Embree
/// supersampled at N×N rays per element (`--supersample N`, default 4; raycast.hpp:
/// cast_supersampled): per element the face of largest anti-aliased coverage against the
/// face most of the rays see, classed as above (visibility_compare.hpp: compare_antialiased;
/// interior disagreement judged by the two faces' depths at the element centre), and
/// the tone image (Frame 3's, before the sensor) against the rays' mean fogged tone:
/// RMSE, largest difference and the fraction of elements more than 8 levels apart. The
/// frame is rendered anti-aliased for this whatever its `[render] antialias` says. In
/// the JSON as `antialiased` (the totals, lowest agreement, `tone_rmse`, `tone_max`,
/// `tone_outlier_fraction`, `supersample`) and per frame as `frames[].antialiased`;
/// the CSV stays point-sampled. `--fail-below` judges the point-sampled agreement.
///
/// With `--fail-below FRACTION`, a frame whose agreement is below FRACTION makes the
/// command fail (exit code 1, a message naming the frames) after the reports are written.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/frame_spec.hpp"
#include "raycast/flicker.hpp"
#include "raycast/visibility_compare.hpp"

namespace CLI {
class App;
}

namespace aeoss {

struct CrosscheckOptions {
  std::filesystem::path flightpath;
  std::filesystem::path out = "out";
  std::string frames = "all";
  std::optional<double> fail_below;  ///< lowest acceptable agreement per frame, 0–1
  bool diff_images = false;
  int threads = 0;  ///< 0: all cores
  int flicker = 0;  ///< N of the supersampled ray cast whose flicker is measured; 0: none
  int flicker_reference = 12;  ///< N of the reference
  bool antialiased = false;    ///< also check the anti-aliased output against N×N rays
  int supersample = 4;         ///< N of that supersampled cast
  bool quiet = false;
};

struct FrameCheck {
  int frame = 0;
  Comparison comparison;  ///< without the per-element classes
  double scan_ms = 0.0;
  double embree_ms = 0.0;
  /// With --antialiased: the anti-aliased output against the supersampled cast.
  std::optional<Comparison> antialiased;  ///< without the per-element classes
  ToneDifference tones;
};

struct CrosscheckSummary {
  std::filesystem::path directory;
  std::vector<FrameCheck> frames;  ///< in frame order
  Comparison total;                ///< summed over the frames
  double lowest_agreement = 1.0;
  int lowest_agreement_frame = 0;
  /// With --antialiased: summed over the frames, and the lowest agreement.
  std::optional<Comparison> antialiased_total;
  double antialiased_lowest = 1.0;
  ToneDifference tones;
  std::vector<int> below;  ///< frames under --fail-below
  /// With --flicker: scan-line, ray casting at 1 and at N×N rays per element.
  std::optional<Flicker> scan_line_flicker, scan_line_point_flicker, ray_flicker,
      supersampled_flicker;
};

/// Thrown, after the reports are written, when frames fall under `--fail-below`.
class CrosscheckFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void setup_crosscheck(CLI::App& app, CrosscheckOptions& options);
/// Throws InputError for bad input (before anything is written), OutputError when a
/// report cannot be written, CrosscheckFailed under --fail-below.
CrosscheckSummary run_crosscheck(const CrosscheckOptions& options);

/// One CSV row for a frame (no trailing newline), and the header row.
std::string crosscheck_csv_header();
std::string crosscheck_csv_row(const FrameCheck& check, const Environment& env);

}  // namespace aeoss
