#include "app/batch.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <set>

#include "core/error.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

SensorChoice::SensorChoice(const std::optional<std::string>& name,
                           const std::vector<std::string>& sets)
    : overrides(sets) {
  if (name) {
    SensorSettings s;
    if (!sensor_preset(*name, s)) {
      std::string names;
      for (auto n : sensor_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
      throw UsageError(
          fmt::format("--preset: unknown sensor preset \"{}\" (known: {})", *name, names));
    }
    preset = s;
  }
}

SensorSettings SensorChoice::settings_for(const SensorSettings& from_input, const FrameSpec& spec,
                                          const std::string& where) const {
  SensorSettings s = overrides.apply(preset ? *preset : from_input);
  if (const std::string problem = validate(s, element_size(spec.camera)); !problem.empty())
    throw InputError({where}, "sensor", fmt::format("frame {}: {}", spec.frame, problem));
  return s;
}

std::vector<int> auto_gain_frames(const std::vector<FrameSpec>& specs) {
  std::set<int> frames;
  for (const FrameSpec& s : specs)
    if (s.sensor.auto_gain.enabled)
      for (int f = window_start(s.frame, s.sensor.auto_gain.window); f <= s.frame; ++f)
        frames.insert(f);
  return {frames.begin(), frames.end()};
}

std::optional<ToneRange> auto_gain_range(const FrameSpec& spec,
                                         const std::map<int, ToneHistogram>& histograms) {
  const AutoGain& a = spec.sensor.auto_gain;
  if (!a.enabled) return std::nullopt;
  std::vector<const ToneHistogram*> window;
  for (int f = window_start(spec.frame, a.window); f <= spec.frame; ++f)
    window.push_back(&histograms.at(f));
  return window_range(window, a.low_percent, a.high_percent);
}

std::string frame_description(const nlohmann::json& record) { return record.dump(); }

Progress::Progress(std::size_t total, bool quiet)
    : total_(total),
      show_(!quiet && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::frame_done() {
  const std::lock_guard lock(mutex_);
  ++done_;
  if (!show_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done_ != total_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double rate = seconds > 0.0 ? static_cast<double>(done_) / seconds : 0.0;
  const double left = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
  const auto l = static_cast<long>(left + 0.5);
  fmt::print(stderr, "\r{:>6}/{} frames  {:6.1f} frames/s  {}:{:02d} left ", done_, total_, rate,
             l / 60, l % 60);
  std::fflush(stderr);
}

void Progress::finish() {
  const std::lock_guard lock(mutex_);
  if (show_ && done_ > 0) fmt::print(stderr, "\n");
}

void write_manifest(const std::filesystem::path& dir, nlohmann::json header, int frame_count,
                    ImageFormat format, const std::map<int, nlohmann::json>& fresh) {
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 1; f <= frame_count; ++f) {
    if (auto it = fresh.find(f); it != fresh.end()) {
      frames.push_back(it->second);
      continue;
    }
    const auto file = dir / frame_file_name(f, frame_count, format);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) continue;
    const std::string description = read_description(file);
    const auto record = nlohmann::json::parse(description, nullptr, false);
    if (!record.is_discarded() && record.is_object()) frames.push_back(record);
  }
  header["frame_count"] = frame_count;
  header["format"] = to_string(format);
  header["pattern"] = frame_file_pattern(frame_count, format);
  header["frames_present"] = frames.size();
  header["frames"] = std::move(frames);
  write_text_atomically(dir / "manifest.json", header.dump(2) + "\n");
}

}  // namespace aeoss
