#pragma once
/// What the batch verbs (`render`, `sensor`) share: the sensor settings a command line
/// chooses, automatic gain's window of frames, frame validity for `--resume`, the
/// progress line, and the manifest assembled from every frame in the folder.
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_spec.hpp"
#include "flight/sensor_reader.hpp"
#include "output/output.hpp"
#include "sensor/auto_gain.hpp"

namespace aeoss {

/// `--preset NAME` (replaces the sensor settings the input gives, keys and all) and
/// `--set key=value` (applied on top, in order).
struct SensorChoice {
  std::optional<SensorSettings> preset;
  SensorOverrides overrides;
  /// Checks the preset name (`UsageError`) and the overrides (`InputError`).
  SensorChoice(const std::optional<std::string>& preset, const std::vector<std::string>& sets);
  /// The settings for a frame whose input gives `from_input`; validated for the
  /// frame's element size (`InputError` naming `where`).
  [[nodiscard]] SensorSettings settings_for(const SensorSettings& from_input, const FrameSpec& spec,
                                            const SourceLocation& where) const;
};

/// A CLI11 check that a value is digits only (CLI11 alone turns "-1" into 2^64 − 1
/// for an unsigned option).
std::function<std::string(const std::string&)> unsigned_integer_check();

/// The frames whose tone histograms automatic gain needs for these frames (each
/// frame with automatic gain needs its window), sorted.
std::vector<int> auto_gain_frames(const std::vector<FrameSpec>& specs);
/// The smoothed range for a frame with automatic gain, from the histograms of its
/// window; nullopt when the frame has none.
std::optional<ToneRange> auto_gain_range(const FrameSpec& spec,
                                         const std::map<int, ToneHistogram>& histograms);

/// The description embedded in a frame file: its manifest record from `frame_record`
/// (nothing Frames 1–3 computed, so a frame from the tape embeds the same).
std::string frame_description(const nlohmann::json& record);

/// "frames done, rate, time left" on one terminal line (stderr, only when it is a
/// terminal and not `--quiet`), at most four times a second. Thread-safe.
class Progress {
 public:
  Progress(std::size_t total, bool quiet);
  void frame_done();
  void finish();

 private:
  std::size_t total_, done_ = 0;
  bool show_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

/// Writes `<dir>/manifest.json`: `header` plus `frames`, one record per frame of the
/// sequence present in the folder, in frame order — `fresh` records for frames
/// written by this run, the embedded record of every other frame file found (from an
/// earlier run or another chunk of a split range). The cost grows with the frames
/// present (one folder listing), not with the sequence's length, and the records are
/// streamed to the file one at a time. The per-run fields of a record (`faces`,
/// `timings_ms`, `crosscheck`) are only in the records of frames this run wrote.
void write_manifest(const std::filesystem::path& dir, nlohmann::json header, int frame_count,
                    ImageFormat format, const std::map<int, nlohmann::json>& fresh);

/// The frame numbers of the files `frame_<digits><ext>` in `dir` named exactly as
/// `frame_file_name` names a frame of this sequence, sorted.
std::vector<int> frames_present(const std::filesystem::path& dir, int frame_count,
                                ImageFormat format);

/// Runs `write`; an `OutputError` it throws is thrown again prefixed with "frame N: ".
void naming_frame(int frame, const std::function<void()>& write);

/// `--resume`: removes the temporary files a killed run left in `dir` (and `dir/tape`).
void remove_stale_output(const std::filesystem::path& dir, bool tape);

}  // namespace aeoss
