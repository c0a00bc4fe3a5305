#pragma once
/// Writing a sequence: numbered display frames in a chosen format with their
/// description embedded, the manifest, and the tape. Each file is written atomically
/// (a temporary name in the same folder, then a rename), so a final name is never a
/// partial file; a failed write removes its temporary file and throws an
/// `OutputError` naming the path and the reason.
///
/// Formats (`ImageFormat`): 8-bit PNG (the default), 16-bit PNG, 16-bit TIFF, and
/// OpenEXR (one float channel `Y`, the display level over its top level, 0–1). Every
/// frame embeds its manifest record (camera, time, conditions, sensor settings, seed)
/// as JSON in the image's `ImageDescription`; the record holds nothing that changes
/// from run to run (no timings), so the bytes are the same for any run.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame_spec.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

enum class ImageFormat { png8, png16, tiff, exr };

/// How a format stores a display level.
enum class SampleType {
  uint8,   ///< the level scaled to 0–255 (`display8`)
  uint16,  ///< the level scaled to 0–65535 (`display16`)
  float32  ///< the level over its top level, 0–1
};

/// A row of the format table: what `--format` names it, its file extension, its
/// sample type, and the encoder's compression (PNG files go through libspng, which
/// takes none; the others through OpenImageIO with this `compression` attribute).
struct ImageFormatEntry {
  ImageFormat value;
  std::string_view name;
  std::string_view extension;
  SampleType sample;
  std::string_view compression;
};
inline constexpr ImageFormatEntry image_formats[] = {
    {ImageFormat::png8, "png", ".png", SampleType::uint8, ""},
    {ImageFormat::png16, "png16", ".png", SampleType::uint16, ""},
    {ImageFormat::tiff, "tiff", ".tif", SampleType::uint16, "zip"},
    {ImageFormat::exr, "exr", ".exr", SampleType::float32, "zip"},
};
constexpr std::span<const ImageFormatEntry> names(ImageFormat) { return image_formats; }
/// The format's row of the table.
const ImageFormatEntry& format_entry(ImageFormat format);
/// Whether frames of the format are encoded by the image codec (OpenImageIO, loaded on
/// use: output/image_codec.hpp); PNG frames are encoded by libspng.
bool uses_image_codec(ImageFormat format);

/// `png` (8-bit), `png16`, `tiff` (16-bit), `exr`; nullopt for anything else.
std::optional<ImageFormat> parse_image_format(std::string_view name);
std::string_view to_string(ImageFormat format);
/// `.png`, `.tif`, `.exr`.
std::string_view extension(ImageFormat format);

/// `frame_0001.png`: 1-based, zero-padded to at least four digits (more when the
/// sequence has more frames), so that `ffmpeg -i frame_%04d.png` reads the sequence.
std::string frame_file_name(int frame, int frame_count, ImageFormat format = ImageFormat::png8);
/// The printf-style pattern of the same names (`frame_%04d.png`).
std::string frame_file_pattern(int frame_count, ImageFormat format = ImageFormat::png8);

/// The frame number of a file name `frame_<digits><extension>` (`.png`, `.tif`, `.exr`),
/// or nullopt for any other name; `only` restricts the extension.
std::optional<int> frame_number_of(const std::string& file_name, std::string_view only = {});

/// Writes a display frame with `description` embedded (`ImageDescription`).
void write_frame(const std::filesystem::path& file, const DisplayImage& image, ImageFormat format,
                 const std::string& description = {});
/// Writes an 8-bit grey PNG of the display image.
void write_png8(const std::filesystem::path& file, const DisplayImage& image);
/// Writes text (the manifest, reports) atomically.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);
/// Creates an output folder (and its parents); failure is an `OutputError` naming it.
void create_output_folder(const std::filesystem::path& folder);

/// True when `file` decodes completely as a width × height single-channel image whose
/// embedded description equals `description` (so a frame from other settings, a
/// truncated file or a different size is not valid).
bool frame_is_valid(const std::filesystem::path& file, int width, int height,
                    const std::string& description);
/// The embedded description of an image file (empty when it has none or cannot be read).
std::string read_description(const std::filesystem::path& file);

/// An image file as grey values on the 0–255 scale (the first channel; any bit depth,
/// scaled to full range). Throws `InputError` naming the file when it cannot be read.
Image<float> read_grey(const std::filesystem::path& file);

/// The manifest entry of one frame: frame, file, time, camera (geodetic, ENU,
/// attitude, field of view, resolution), conditions, sensor settings and seed.
nlohmann::json frame_record(const FrameSpec& spec, const std::string& file);

/// Sensor settings as JSON and back (the manifest, the tape, embedded metadata).
nlohmann::json sensor_json(const SensorSettings& settings);
SensorSettings sensor_from_json(const nlohmann::json& json);
/// A whole frame specification, exactly (doubles round-trip), and back.
nlohmann::json frame_spec_json(const FrameSpec& spec);
FrameSpec frame_spec_from_json(const nlohmann::json& json);

}  // namespace aeoss
