#include "app/batch.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string_view>

#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

SensorChoice::SensorChoice(const std::optional<std::string>& name,
                           const std::vector<std::string>& sets)
    : overrides(sets) {
  if (name) {
    SensorSettings s;
    if (!sensor_preset(*name, s))
      throw UsageError(fmt::format("--preset: unknown sensor preset \"{}\" (known: {})", *name,
                                   known_preset_names()));
    preset = s;
  }
}

SensorSettings SensorChoice::settings_for(const SensorSettings& from_input, const FrameSpec& spec,
                                          const SourceLocation& where) const {
  SensorSettings s = overrides.apply(preset ? *preset : from_input);
  if (const std::string problem = validate(s, element_size(spec.camera)); !problem.empty())
    throw InputError(where, "sensor", fmt::format("frame {}: {}", spec.frame, problem));
  return s;
}

void add_threads_option(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
}

void add_sensor_options(CLI::App& cmd, std::optional<std::string>& preset,
                        std::vector<std::string>& sets, const std::string& replacing) {
  cmd.add_option("--preset", preset,
                 "sensor preset replacing " + replacing + ": " + known_preset_names());
  cmd.add_option("--set", sets, "sensor setting key=value (any [sensor] key; repeatable)");
}

void add_quiet_flag(CLI::App& cmd, bool& quiet) {
  cmd.add_flag("--quiet", quiet, "print nothing but errors");
}

std::function<std::string(const std::string&)> unsigned_integer_check() {
  return [](const std::string& text) -> std::string {
    constexpr std::string_view max = "18446744073709551615";  // 2^64 - 1
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
      return "\"" + text + "\" is not a whole number of 0 or more";
    const std::size_t first = std::min(text.find_first_not_of('0'), text.size() - 1);
    const std::string_view digits = std::string_view(text).substr(first);
    if (digits.size() > max.size() || (digits.size() == max.size() && digits > max))
      return "\"" + text + "\" is more than " + std::string(max);
    return {};
  };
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

// ASCII (non-ASCII characters escaped): a PNG tEXt chunk holds Latin-1 only.
std::string frame_description(const nlohmann::json& record) { return record.dump(-1, ' ', true); }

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

std::vector<int> frames_present(const std::filesystem::path& dir, int frame_count,
                                ImageFormat format) {
  std::vector<int> frames;
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) return frames;
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    const std::optional<int> f = frame_number_of(name, extension(format));
    if (!f || *f < 1 || *f > frame_count || name != frame_file_name(*f, frame_count, format))
      continue;
    std::error_code type;
    if (it->is_regular_file(type)) frames.push_back(*f);
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

namespace {

/// `text` as a JSON string, escaped exactly as nlohmann escapes it (see append_json).
void append_string(std::string& out, const std::string& text) {
  if (std::any_of(text.begin(), text.end(), [](char c) { return (c & 0x80) != 0; })) {
    out += nlohmann::json(text).dump();
    return;
  }
  out += '"';
  std::size_t run = 0;  // start of the characters not yet appended (appended in bulk)
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) > 0x1F && c != '"' && c != '\\') continue;
    out.append(text, run, i - run);
    run = i + 1;
    switch (c) {
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      default: {
        char escaped[8];
        std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
        out += escaped;
      }
    }
  }
  out.append(text, run, text.size() - run);
  out += '"';
}

/// Appends `value` to `out` exactly as `json::dump(2)` prints it nested at `indent`
/// spaces (every line after the first indented by that much more), without building the
/// text of the whole value: objects and arrays as nlohmann's pretty printer lays them out
/// (keys in its sorted order), numbers through nlohmann's own conversions (Grisu2 for
/// floating point, null for NaN and infinity), ASCII strings escaped as it escapes them.
/// A string with a byte over 0x7F, and any binary value, goes through nlohmann itself
/// (its UTF-8 decoding, and its error on invalid UTF-8, stay exactly its own).
void append_json(std::string& out, const nlohmann::json& value, int indent) {
  using nlohmann::json;
  switch (value.type()) {
    case json::value_t::object: {
      const auto& object = value.get_ref<const json::object_t&>();
      if (object.empty()) {
        out += "{}";
        return;
      }
      out += "{\n";
      bool first = true;
      for (const auto& [key, member] : object) {
        if (!first) out += ",\n";
        first = false;
        out.append(static_cast<std::size_t>(indent + 2), ' ');
        append_string(out, key);
        out += ": ";
        append_json(out, member, indent + 2);
      }
      out += '\n';
      out.append(static_cast<std::size_t>(indent), ' ');
      out += '}';
      return;
    }
    case json::value_t::array: {
      const auto& array = value.get_ref<const json::array_t&>();
      if (array.empty()) {
        out += "[]";
        return;
      }
      out += "[\n";
      for (std::size_t i = 0; i < array.size(); ++i) {
        if (i > 0) out += ",\n";
        out.append(static_cast<std::size_t>(indent + 2), ' ');
        append_json(out, array[i], indent + 2);
      }
      out += '\n';
      out.append(static_cast<std::size_t>(indent), ' ');
      out += ']';
      return;
    }
    case json::value_t::string:
      append_string(out, value.get_ref<const json::string_t&>());
      return;
    case json::value_t::boolean:
      out += value.get<bool>() ? "true" : "false";
      return;
    case json::value_t::null:
      out += "null";
      return;
    case json::value_t::number_integer: {
      char digits[24];
      const auto end = std::to_chars(digits, digits + sizeof digits, value.get<std::int64_t>()).ptr;
      out.append(digits, static_cast<std::size_t>(end - digits));
      return;
    }
    case json::value_t::number_unsigned: {
      char digits[24];
      const auto end =
          std::to_chars(digits, digits + sizeof digits, value.get<std::uint64_t>()).ptr;
      out.append(digits, static_cast<std::size_t>(end - digits));
      return;
    }
    case json::value_t::number_float: {
      const double x = value.get<double>();
      if (!std::isfinite(x)) {
        out += "null";
        return;
      }
      char digits[64];
      const char* end = nlohmann::detail::to_chars(digits, digits + sizeof digits, x);
      out.append(digits, static_cast<std::size_t>(end - digits));
      return;
    }
    case json::value_t::binary:
    case json::value_t::discarded:
    default: {
      // Not in a manifest; nlohmann's own output, re-indented.
      const std::string text = value.dump(2);
      const std::string pad(static_cast<std::size_t>(indent), ' ');
      for (const char c : text) {
        out += c;
        if (c == '\n') out += pad;
      }
      return;
    }
  }
}

/// Streams `value` (nested at `indent`) into `file` through a buffer of about 1 MiB.
class JsonStream {
 public:
  explicit JsonStream(CheckedFile& file) : file_(file) { buffer_.reserve(2u << 20); }
  void text(std::string_view t) {
    buffer_ += t;
    spill();
  }
  void key(const std::string& k) {
    append_string(buffer_, k);
    spill();
  }
  void value(const nlohmann::json& v, int indent) {
    append_json(buffer_, v, indent);
    spill();
  }
  void flush() {
    file_.write(buffer_);
    buffer_.clear();
  }

 private:
  void spill() {
    if (buffer_.size() >= (1u << 20)) flush();
  }
  CheckedFile& file_;
  std::string buffer_;
};

}  // namespace

void write_manifest(const std::filesystem::path& dir, nlohmann::json header, int frame_count,
                    ImageFormat format, const std::vector<int>& fresh,
                    const std::function<std::string(int frame)>& record_text_of) {
  std::vector<int> frames = frames_present(dir, frame_count, format);
  frames.insert(frames.end(), fresh.begin(), fresh.end());
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  header["frame_count"] = frame_count;
  header["format"] = to_string(format);
  header["pattern"] = frame_file_pattern(frame_count, format);
  header["frames"] = nullptr;  // a place holder: the records are streamed in its place
  header.erase("frames_present");
  // The same bytes as `header.dump(2)` with the records and their count in it (keys in
  // nlohmann's sorted order: "frames" comes just before "frames_present").
  write_atomically(dir / "manifest.json", [&](CheckedFile& file) {
    JsonStream out(file);
    out.text("{");
    bool first_key = true;
    for (auto item = header.begin(); item != header.end(); ++item) {
      out.text(first_key ? "\n  " : ",\n  ");
      first_key = false;
      out.key(item.key());
      out.text(": ");
      if (item.key() != "frames") {
        out.value(item.value(), 2);
        continue;
      }
      std::size_t count = 0;
      for (int f : frames) {
        if (std::binary_search(fresh.begin(), fresh.end(), f)) {
          out.text(count == 0 ? "[\n    " : ",\n    ");
          out.text(record_text_of(f));
        } else {
          const nlohmann::json record = nlohmann::json::parse(
              read_description(dir / frame_file_name(f, frame_count, format)), nullptr, false);
          if (record.is_discarded() || !record.is_object()) continue;
          out.text(count == 0 ? "[\n    " : ",\n    ");
          out.value(record, 4);
        }
        ++count;
      }
      out.text(count == 0 ? "[]" : "\n  ]");
      out.text(fmt::format(",\n  \"frames_present\": {}", count));
    }
    out.text("\n}\n");
    out.flush();
  });
}

void write_manifest(const std::filesystem::path& dir, nlohmann::json header, int frame_count,
                    ImageFormat format, const std::map<int, nlohmann::json>& fresh) {
  std::vector<int> frames;
  for (const auto& entry : fresh) frames.push_back(entry.first);
  write_manifest(dir, std::move(header), frame_count, format, frames,
                 [&](int frame) { return manifest_record_text(fresh.at(frame)); });
}

std::string manifest_record_text(const nlohmann::json& record) {
  std::string text;
  append_json(text, record, 4);
  return text;
}

void naming_frame(int frame, const std::function<void()>& write) {
  try {
    write();
  } catch (const OutputError& e) {
    throw OutputError(fmt::format("frame {}: {}", frame, e.what()));
  }
}

ImageFormat image_format_option(const std::string& name) {
  const std::optional<ImageFormat> format = parse_image_format(name);
  if (!format)
    throw UsageError("--format: \"" + name + "\" is not one of " + known_names<ImageFormat>());
  return *format;
}

FrameBatch::FrameBatch(BatchSettings settings, std::vector<FrameSpec> specs)
    : settings_(std::move(settings)), specs_(std::move(specs)) {
  const std::size_t n = specs_.size();
  files_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    files_[i] = frame_file_name(specs_[i].frame, settings_.frame_count, settings_.format);
    todo_.push_back(i);
  }
  if (settings_.threads > 0)
    thread_limit_.emplace(tbb::global_control::max_allowed_parallelism, settings_.threads);
}

void FrameBatch::skip_done(const std::function<bool(const FrameSpec&)>& also_done) {
  if (!settings_.resume) return;
  std::vector<std::size_t> todo;
  for (std::size_t i : todo_) {
    const FrameSpec& spec = specs_[i];
    const bool done =
        frame_is_valid(settings_.directory / files_[i], spec.camera.width, spec.camera.height,
                       frame_description(frame_record(spec, files_[i]))) &&
        (!also_done || also_done(spec));
    if (!done) todo.push_back(i);
  }
  todo_ = std::move(todo);
}

void FrameBatch::create_folders() {
  create_output_folder(settings_.directory);
  for (const std::string& sub : settings_.subfolders)
    create_output_folder(settings_.directory / sub);
  if (settings_.resume) {
    remove_stale_temporaries(settings_.directory);
    for (const std::string& sub : settings_.subfolders)
      remove_stale_temporaries(settings_.directory / sub);
  }
}

void FrameBatch::redo(const std::function<bool(const FrameSpec&)>& again) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0, t = 0; i < specs_.size(); ++i) {
    if (t < todo_.size() && todo_[t] == i) {
      todo.push_back(i);
      ++t;
    } else if (again(specs_[i])) {
      todo.push_back(i);
    }
  }
  todo_ = std::move(todo);
}

std::map<int, ToneHistogram> FrameBatch::auto_gain_histograms(
    const std::function<ToneHistogram(int frame)>& histogram) const {
  std::vector<FrameSpec> pending;
  for (std::size_t i : todo_) pending.push_back(specs_[i]);
  const std::vector<int> frames = auto_gain_frames(pending);
  std::vector<ToneHistogram> h(frames.size());
  tbb::parallel_for(std::size_t{0}, frames.size(), [&](std::size_t i) {
    if (InterruptWatch::received()) return;  // the run ends before its first frame
    h[i] = histogram(frames[i]);
  });
  std::map<int, ToneHistogram> out;
  for (std::size_t i = 0; i < frames.size(); ++i) out.emplace(frames[i], h[i]);
  return out;
}

void FrameBatch::run(const FrameWork& work) {
  Progress progress(todo_.size(), settings_.quiet);
  complete_.assign(todo_.size(), 0);
  records_ = std::make_unique<Spool>(settings_.directory, todo_.size());
  tbb::parallel_for(std::size_t{0}, todo_.size(), [&](std::size_t t) {
    if (InterruptWatch::received()) return;  // frames in flight finish; no new ones start
    const std::size_t i = todo_[t];
    nlohmann::json record = frame_record(specs_[i], files_[i]);
    work(i, specs_[i], record);
    naming_frame(specs_[i].frame, [&] { records_->put(t, manifest_record_text(record)); });
    complete_[t] = 1;
    progress.frame_done();
  });
  progress.finish();
}

std::vector<int> FrameBatch::completed() const {
  std::vector<int> frames;
  for (std::size_t t = 0; t < complete_.size(); ++t)
    if (complete_[t]) frames.push_back(specs_[todo_[t]].frame);
  return frames;
}

void FrameBatch::write_manifest(const nlohmann::json& header) const {
  std::vector<int> fresh;  // frame numbers, and where each one's record is
  std::map<int, std::size_t> slot;
  for (std::size_t t = 0; t < complete_.size(); ++t) {
    if (!complete_[t]) continue;
    fresh.push_back(specs_[todo_[t]].frame);
    slot.emplace(fresh.back(), t);
  }
  std::sort(fresh.begin(), fresh.end());
  aeoss::write_manifest(settings_.directory, header, settings_.frame_count, settings_.format, fresh,
                        [&](int frame) { return records_->get(slot.at(frame)); });
}

void FrameBatch::end() const {
  if (const int signal = InterruptWatch::received())
    throw Interrupted(signal, completed().size(), todo_.size());
}

}  // namespace aeoss
