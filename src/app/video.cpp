#include "app/video.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace aeoss {

void setup_video(CLI::App& app, VideoOptions& o) {
  auto* cmd = app.add_subcommand("video", "assemble a sequence's frames into a video with ffmpeg");
  cmd->add_option("sequence", o.sequence, "sequence folder (OUT/<sequence>, with manifest.json)")
      ->required();
  cmd->add_option("--output", o.output, "MP4 file (default: <sequence folder>/<sequence>.mp4)");
  cmd->add_flag("--ffv1", o.ffv1, "also write a lossless FFV1 video (.mkv)");
  cmd->add_option("--ffmpeg", o.ffmpeg, "ffmpeg program (default: ffmpeg on PATH)");
  cmd->add_flag("--quiet", o.quiet, "print nothing but errors");
}

std::filesystem::path find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, colon - start)) / name;
    if (colon > start && access(candidate.c_str(), X_OK) == 0) return candidate;
    start = colon + 1;
  }
  return {};
}

namespace {

/// Runs a program with arguments (no shell); its exit status.
int run_program(const std::vector<std::string>& args, bool quiet) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (quiet) {
      std::FILE* null = std::fopen("/dev/null", "w");
      if (null) dup2(fileno(null), STDERR_FILENO);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::vector<std::filesystem::path> run_video(const VideoOptions& o) {
  const auto manifest_file = o.sequence / "manifest.json";
  std::ifstream in(manifest_file);
  if (!in) throw InputError({manifest_file.string()}, "", "cannot open the sequence's manifest");
  const auto m = nlohmann::json::parse(in, nullptr, false);
  if (m.is_discarded() || !m.contains("fps") || !m.contains("pattern") || !m.contains("frames"))
    throw InputError({manifest_file.string()}, "",
                     "not a sequence manifest (needs fps, pattern, frames)");
  const double fps = m["fps"].get<double>();
  const std::string pattern = m["pattern"].get<std::string>();
  const std::string name = m.value("sequence", o.sequence.filename().string());
  std::vector<int> frames;
  for (const auto& f : m["frames"]) frames.push_back(f["frame"].get<int>());
  if (frames.empty())
    throw InputError({manifest_file.string()}, "frames", "the sequence has no frames");
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i] != frames[i - 1] + 1)
      throw InputError(
          {manifest_file.string()}, "frames",
          fmt::format(
              "frames are not contiguous (frame {} follows {}); render the missing ones first",
              frames[i], frames[i - 1]));
  const std::filesystem::path ffmpeg = find_program(o.ffmpeg);
  if (ffmpeg.empty())
    throw OutputError(fmt::format(
        "{}: ffmpeg not found (install it, e.g. apt-get install ffmpeg, or pass --ffmpeg PATH)",
        o.ffmpeg));

  struct Job {
    std::filesystem::path file;
    std::vector<std::string> codec;
  };
  std::vector<Job> jobs{
      {o.output.empty() ? o.sequence / (name + ".mp4") : o.output,
       {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "16", "-movflags", "+faststart"}}};
  if (o.ffv1) {
    auto mkv = jobs[0].file;
    jobs.push_back({mkv.replace_extension(".mkv"), {"-c:v", "ffv1", "-level", "3"}});
  }
  std::vector<std::filesystem::path> written;
  for (const Job& job : jobs) {
    const auto tmp = job.file.parent_path() /
                     ("." + job.file.stem().string() + ".tmp" + job.file.extension().string());
    std::vector<std::string> args{ffmpeg.string(),
                                  "-y",
                                  "-loglevel",
                                  "error",
                                  "-framerate",
                                  fmt::format("{}", fps),
                                  "-start_number",
                                  std::to_string(frames.front()),
                                  "-i",
                                  (o.sequence / pattern).string(),
                                  "-frames:v",
                                  std::to_string(frames.size())};
    args.insert(args.end(), job.codec.begin(), job.codec.end());
    args.push_back(tmp.string());
    const int status = run_program(args, o.quiet);
    std::error_code ec;
    if (status != 0) {
      std::filesystem::remove(tmp, ec);
      throw OutputError(
          fmt::format("{}: ffmpeg failed (exit status {})", job.file.string(), status));
    }
    std::filesystem::rename(tmp, job.file, ec);
    if (ec) throw OutputError(fmt::format("{}: cannot write: {}", job.file.string(), ec.message()));
    if (!o.quiet)
      fmt::print("video: {} ({} frames at {} fps)\n", job.file.string(), frames.size(), fps);
    written.push_back(job.file);
  }
  return written;
}

}  // namespace aeoss
