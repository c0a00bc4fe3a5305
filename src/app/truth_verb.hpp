#pragma once
/// Ground truth (analysis/truth.hpp) as files: `aeoss render FLIGHTPATH --truth` writes
/// it beside the display frames, `aeoss truth FLIGHTPATH` alone (Frames 1–3, no display
/// frames), into `<out>/<sequence>/truth/`:
///
///  - `frame_0001.exr` …: channels `object`, `class` (uint32 ids) and `Z` (range,
///    metres) — output/truth_image.hpp;
///  - `frame_0001.json` …: the frame's camera (intrinsics, world-from-camera, geodetic
///    pose) and every object in view with its box, pixels, fraction, truncation, range,
///    direction and run-length mask (analysis/truth.hpp);
///  - `legend.json`: the id → object name and class id → class name legend (also in
///    `manifest.json` under `truth` when rendered);
///  - `coco.json`: the whole sequence in COCO detection format — `images` (one per frame
///    present, `file_name` the display frame), `annotations` (one per object in view and
///    frame: `bbox`, `area` = mask pixels, `segmentation` as uncompressed RLE,
///    `iscrowd` 0, `category_id` its class; objects under the visible-pixel threshold
///    have `ignore` 1 and `below_threshold` true), `categories` (the classes);
///  - `objects.csv`: one row per object in view per frame.
/// `coco.json` and `objects.csv` are assembled from every frame whose `frame_NNNN.json`
/// is in the folder: the frames this writer wrote from the text it kept of them, the
/// others (an earlier run's) from their files. So runs over parts of a range leave the
/// whole sequence's files, and the bytes are the same for any thread count or split.
/// Every file is written atomically.
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/truth.hpp"
#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "illuminate/illuminate.hpp"
#include "output/truth_image.hpp"
#include "scan/scan.hpp"

namespace CLI {
class App;
}

namespace aeoss {

/// Visible pixels under which an object is marked `below_threshold` (default).
inline constexpr double default_truth_min_pixels = 4.0;

/// Adds `name` (`--truth-compression`, `--compression`): none, rle, zips, zip or piz.
void add_truth_compression_option(CLI::App& command, const std::string& name,
                                  TruthCompression& compression);

class TruthWriter {
 public:
  /// `directory` is the sequence folder; creates `truth/` in it.
  TruthWriter(const Environment& env, const std::filesystem::path& directory, int frame_count,
              double min_visible_pixels, TruthCompression compression = default_truth_compression);
  /// One frame's truth files; thread-safe. `env` is the frame's (the compiled scene, or
  /// its per-frame terrain: app/frame_terrain.hpp). Returns the manifest record's
  /// `truth` entry.
  nlohmann::json write(const Environment& env, const FrameSpec& spec, const ToneFrame& frame,
                       const std::vector<double>& coverage, const std::string& display_file);
  /// True when the frame's truth files are there (for `--resume`).
  [[nodiscard]] bool has_frame(int frame) const;
  /// `legend.json`, `coco.json` and `objects.csv` of every frame whose record is in the
  /// folder: from the text kept of the frames written here, from the files for the rest.
  void finish(const std::string& sequence);
  [[nodiscard]] nlohmann::json legend() const { return legend_json(legend_); }
  [[nodiscard]] const TruthLegend& truth_legend() const { return legend_; }

 private:
  const Environment& env_;
  TruthLegend legend_;
  std::filesystem::path folder_;
  int frame_count_;
  double min_pixels_;
  TruthCompression compression_;
  /// A frame's part of the sequence files, as text: its COCO image entry, its COCO
  /// annotations (comma-joined) and its objects.csv rows.
  struct Share {
    std::string image, annotations, csv;
  };
  std::mutex mutex_;
  std::map<int, Share> shares_;  ///< of the frames written here, by frame
};

/// Frames 1–3 of one frame (illumination, view, scan), with the per-object coverage.
ToneFrame frames_one_to_three(const Environment& env, const FrameSpec& spec, ToneCache& cache,
                              std::vector<double>& coverage);

struct TruthOptions {
  std::filesystem::path flightpath;
  std::filesystem::path out = "out";
  std::string frames = "all";
  int threads = 0;
  double min_pixels = default_truth_min_pixels;
  TruthCompression compression = default_truth_compression;
  bool quiet = false;
};

void setup_truth(CLI::App& app, TruthOptions& options);
void run_truth(const TruthOptions& options);

}  // namespace aeoss
