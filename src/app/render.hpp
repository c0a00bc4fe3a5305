#pragma once
/// `aeoss render FLIGHTPATH`: every selected frame of a sequence into
/// `<out>/<sequence>/`, with `manifest.json`.
///
/// Everything that can be wrong with the inputs is found before anything is written:
/// the flight path and scene are read and compiled, and every selected frame's
/// specification is formed; only then is the output folder created. Frames render in
/// parallel (TBB); each frame depends only on its own specification, so the bytes are
/// the same for any thread count and any split of the frame range.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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
};

struct RenderSummary {
  std::filesystem::path directory;
  std::vector<std::string> files;
  std::vector<double> agreement;  ///< per rendered frame, when cross-checked
};

void setup_render(CLI::App& app, RenderOptions& options);
RenderSummary run_render(const RenderOptions& options);

}  // namespace aeoss
