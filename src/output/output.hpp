#pragma once
/// Writing a sequence: numbered display frames and the manifest, each file written
/// atomically (a temporary name in the same folder, then a rename), so a final name
/// is never a partial file. Failures are `OutputError`s naming the path.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/frame_spec.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

/// `frame_0001.png`: 1-based, zero-padded to at least four digits (more when the
/// sequence has more frames), so that `ffmpeg -i frame_%04d.png` reads the sequence.
std::string frame_file_name(int frame, int frame_count);
/// The printf-style pattern of the same names (`frame_%04d.png`).
std::string frame_file_pattern(int frame_count);

/// Writes an 8-bit grey PNG of the display image.
void write_png8(const std::filesystem::path& file, const DisplayImage& image);
/// Writes text (the manifest, reports) atomically.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

/// The manifest entry of one frame: file, time, camera (geodetic, ENU, attitude),
/// conditions, sensor settings and seed.
nlohmann::json frame_record(const FrameSpec& spec, const std::string& file);

}  // namespace aeoss
