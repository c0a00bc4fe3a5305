#pragma once
/// `aeoss video SEQUENCE_DIR`: assembles a sequence's frames into an H.264 MP4
/// (`<dir>/<sequence>.mp4`, yuv420p so that common players open it) and, with
/// `--ffv1`, a lossless FFV1 file (`<dir>/<sequence>.mkv`), by running the ffmpeg
/// program at the manifest's frame rate and frame pattern. The frames must be
/// contiguous (ffmpeg's image sequence reader stops at a gap). Each video is written
/// under a temporary name and renamed when ffmpeg succeeds. ffmpeg missing from PATH
/// is an `OutputError` saying so (exit code 4), before anything is written.
#include <filesystem>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace aeoss {

struct VideoOptions {
  std::filesystem::path sequence;
  std::filesystem::path output;  ///< MP4 path; default `<sequence>/<name>.mp4`
  bool ffv1 = false;
  std::string ffmpeg = "ffmpeg";  ///< program name or path
  bool quiet = false;
};

/// The videos written.
std::vector<std::filesystem::path> run_video(const VideoOptions& options);
void setup_video(CLI::App& app, VideoOptions& options);

/// The program's full path, searching PATH when it has no slash; empty when not found.
std::filesystem::path find_program(const std::string& name);

}  // namespace aeoss
