#pragma once
/// What the batch verbs (`render`, `sensor`, `crosscheck`, `truth`, `acquire`) share:
/// `FrameBatch`, the one loop over a run's frames, and its parts — the sensor settings a
/// command line chooses, automatic gain's window of frames, frame validity for
/// `--resume`, the progress line, and the manifest assembled from every frame in the
/// folder.
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/interrupt.hpp"
#include "core/frame_spec.hpp"
#include "flight/sensor_reader.hpp"
#include "output/output.hpp"
#include "output/spool.hpp"
#include "sensor/auto_gain.hpp"

namespace CLI {
class App;
}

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

/// The options every frame-batch verb spells the same way, added to its subcommand:
/// `--threads N` (0: every core) ...
void add_threads_option(CLI::App& cmd, int& threads);
/// ... `--preset NAME` (a sensor preset replacing `replacing`, e.g. "the flight path's")
/// and `--set key=value` (repeatable), the two inputs of `SensorChoice` ...
void add_sensor_options(CLI::App& cmd, std::optional<std::string>& preset,
                        std::vector<std::string>& sets, const std::string& replacing);
/// ... and `--quiet`.
void add_quiet_flag(CLI::App& cmd, bool& quiet);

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
/// The same, with the fresh records read one at a time as they are written out:
/// `fresh` lists the frames (sorted) and `record_text_of(frame)` gives each one's
/// record as `manifest_record_text` writes it.
void write_manifest(const std::filesystem::path& dir, nlohmann::json header, int frame_count,
                    ImageFormat format, const std::vector<int>& fresh,
                    const std::function<std::string(int frame)>& record_text_of);
/// A frame's record as it stands in the manifest (indented for its place in `frames`).
std::string manifest_record_text(const nlohmann::json& record);

/// The frame numbers of the files `frame_<digits><ext>` in `dir` named exactly as
/// `frame_file_name` names a frame of this sequence, sorted.
std::vector<int> frames_present(const std::filesystem::path& dir, int frame_count,
                                ImageFormat format);

/// Runs `write`; an `OutputError` it throws is thrown again prefixed with "frame N: ".
void naming_frame(int frame, const std::function<void()>& write);

/// `--format NAME` as an `ImageFormat`; a name not in the table is a `UsageError`
/// listing the known ones.
ImageFormat image_format_option(const std::string& name);

/// Where and how a batch runs.
struct BatchSettings {
  std::filesystem::path directory;  ///< the sequence's output folder
  int frame_count = 0;              ///< of the whole sequence: sets the digits of file names
  ImageFormat format = ImageFormat::png8;
  int threads = 0;                      ///< `--threads`; 0: all cores
  bool resume = false;                  ///< `--resume`
  bool quiet = false;                   ///< `--quiet`: no progress line
  std::vector<std::string> subfolders;  ///< created beside the frames (`tape`)
};

/// One run over the selected frames of a sequence, shared by every verb that loops
/// over frames; the verb supplies only what it does to one frame. In order:
///
/// 1. Constructed once every input is read and checked (nothing is written before):
///    names each frame's file (`frame_file_name`), limits the threads, and from then on
///    watches SIGINT and SIGTERM (app/interrupt.hpp). Each frame's manifest record
///    (`frame_record`) is made when it is needed, and once the frame is complete it is
///    kept in a spool file (output/spool.hpp) until the manifest is written, so that
///    memory does not grow with the number of frames.
/// 2. `skip_done` (`--resume` only): frames whose file is valid (`frame_is_valid`: it
///    decodes, has the size and embeds the record) and that `also_done` accepts are
///    not run again.
/// 3. `create_folders`: the folder and its subfolders; with `--resume` the temporary
///    files of a killed run in them are removed. `redo` then puts skipped frames back.
/// 4. `auto_gain_histograms`, then `run`: the frames to do, in parallel. Once a
///    signal has arrived no new frame starts; the frames in flight finish.
/// 5. `write_manifest` (verbs that write frames) of every complete frame and every
///    valid one already present, then `end`, which throws `Interrupted` ("interrupted
///    after N of M frames") if a signal stopped the run.
class FrameBatch {
 public:
  FrameBatch(BatchSettings settings, std::vector<FrameSpec> specs);

  void skip_done(const std::function<bool(const FrameSpec&)>& also_done = {});
  void create_folders();
  /// Frames skipped by `skip_done` for which `again` is true are run after all.
  void redo(const std::function<bool(const FrameSpec&)>& again);

  /// The tone histograms automatic gain needs for the frames to do, by frame number;
  /// `tones` gives one frame's (in parallel). Empty once a signal has arrived.
  std::map<int, ToneHistogram> auto_gain_histograms(
      const std::function<ToneHistogram(int frame)>& histogram) const;

  /// One frame: its index among the selected frames, its specification, and its
  /// manifest record (which the frame may add per-run fields to).
  using FrameWork = std::function<void(std::size_t index, const FrameSpec&, nlohmann::json&)>;
  /// Runs `work` on every frame to do, in parallel, with the progress line.
  void run(const FrameWork& work);

  /// Writes `manifest.json`: `header` and the records of the complete frames and of
  /// the other frames present (see `write_manifest` above).
  void write_manifest(const nlohmann::json& header) const;
  /// Throws `Interrupted` when a signal stopped the run.
  void end() const;

  [[nodiscard]] const std::filesystem::path& directory() const { return settings_.directory; }
  [[nodiscard]] const std::vector<FrameSpec>& specs() const { return specs_; }
  /// The file name of selected frame `index`.
  [[nodiscard]] const std::string& file(std::size_t index) const { return files_[index]; }
  [[nodiscard]] const std::vector<std::string>& files() const { return files_; }
  /// The indices of the frames to do (all selected frames without `--resume`), in order.
  [[nodiscard]] const std::vector<std::size_t>& todo() const { return todo_; }
  /// The frame numbers this run completed, in order.
  [[nodiscard]] std::vector<int> completed() const;

 private:
  BatchSettings settings_;
  std::vector<FrameSpec> specs_;
  std::vector<std::string> files_;
  std::vector<std::size_t> todo_;
  /// The records of the frames this run completed, per entry of todo_, out of memory.
  std::unique_ptr<Spool> records_;
  std::vector<char> complete_;  ///< per entry of todo_
  std::optional<tbb::global_control> thread_limit_;
  InterruptWatch interrupt_watch_;
};

}  // namespace aeoss
