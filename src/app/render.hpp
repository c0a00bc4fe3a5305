#pragma once
/// `aeoss render FLIGHTPATH`: every selected frame of a sequence into
/// `<out>/<sequence>/`, with `manifest.json`, and with `--tape` the pre-Frame-4 tape
/// in `<out>/<sequence>/tape/` (see output/tape.hpp).
///
/// Everything that can be wrong with the inputs is found before anything is written:
/// the flight path and scene are read and compiled, the command line's sensor choice
/// is checked, and every selected frame's specification is formed; only then is the
/// output folder created. Frames render in parallel (TBB); each frame depends only on
/// its own specification (and, with automatic gain, on the tones of its window of
/// preceding frames, which are computed for it), so the bytes are the same for any
/// thread count and any split of the frame range.
///
/// Sensor settings: `--preset NAME` replaces the flight path's `[sensor]` table and
/// its keys with the named preset; `--set key=value` (any `[sensor]` key) applies on
/// top, to every frame.
///
/// `--resume` skips every selected frame whose file is already there and valid: it
/// decodes completely, has the frame's size and embeds exactly the record this run
/// would embed (so a frame from other settings is rendered again). The manifest
/// lists every frame present in the folder, so the last of several runs over parts
/// of a range (or a final `--resume` run) leaves the whole sequence's manifest.
///
/// Automatic gain costs an extra pass of Frames 1–3 over each frame's window, for the
/// tone histograms; nothing else is rendered twice.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "output/truth_image.hpp"

namespace CLI {
class App;
}

namespace aeoss {

struct RenderOptions {
  std::filesystem::path flightpath;
  std::filesystem::path out = "out";
  std::string frames = "all";
  int threads = 0;  ///< 0: all cores
  bool crosscheck = false;
  bool quiet = false;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> preset;  ///< replaces the flight path's sensor settings
  std::vector<std::string> sets;      ///< `key=value` sensor overrides
  std::string format = "png";         ///< png, png16, tiff, exr
  bool tape = false;                  ///< also write the pre-Frame-4 tape
  bool resume = false;                ///< skip frames already written and valid
  bool count_frames = false;          ///< print the number of selected frames, write nothing
  bool truth = false;                 ///< also write the ground truth (app/truth_verb.hpp)
  double truth_min_pixels = 4.0;      ///< visible pixels under which an object is marked
  TruthCompression truth_compression = default_truth_compression;  ///< of the truth EXR
};

struct RenderSummary {
  std::filesystem::path directory;
  std::vector<std::string> files;  ///< every selected frame's file name
  std::vector<int> rendered;       ///< frames rendered by this run (not skipped by --resume)
  std::vector<double> agreement;   ///< per selected frame, when cross-checked (skipped: 0)
};

void setup_render(CLI::App& app, RenderOptions& options);
RenderSummary run_render(const RenderOptions& options);

}  // namespace aeoss
