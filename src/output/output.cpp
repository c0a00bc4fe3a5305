#include "output/output.hpp"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <fstream>
#include <system_error>
#include <unistd.h>

namespace aeoss {

namespace {

int digits(int frame_count) { return std::max(4, static_cast<int>(std::to_string(frame_count).size())); }

/// A temporary name beside `file` that keeps its extension (OpenImageIO picks the
/// format from it) and is unique to this process and thread.
std::filesystem::path temporary_beside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.parent_path() / fmt::format(".{}.{}-{}.tmp{}", file.stem().string(), getpid(),
                                          counter++, file.extension().string());
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: cannot write: {}", file.string(), ec.message()));
  }
}

}  // namespace

std::string frame_file_name(int frame, int frame_count) {
  return fmt::format("frame_{:0{}d}.png", frame, digits(frame_count));
}

std::string frame_file_pattern(int frame_count) {
  return fmt::format("frame_%0{}d.png", digits(frame_count));
}

void write_png8(const std::filesystem::path& file, const DisplayImage& image) {
  const std::filesystem::path tmp = temporary_beside(file);
  std::vector<std::uint8_t> bytes(image.levels.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = image.display8(i);
  auto out = OIIO::ImageOutput::create(tmp.string());
  const OIIO::ImageSpec spec(image.levels.width, image.levels.height, 1, OIIO::TypeDesc::UINT8);
  bool ok = out && out->open(tmp.string(), spec) &&
            out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  if (out) ok = out->close() && ok;
  if (!ok) {
    const std::string why = out ? out->geterror() : OIIO::geterror();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: cannot write: {}", file.string(), why));
  }
  commit(tmp, file);
}

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = temporary_beside(file);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw OutputError(fmt::format("{}: cannot write", file.string()));
    }
  }
  commit(tmp, file);
}

nlohmann::json frame_record(const FrameSpec& s, const std::string& file) {
  const Camera& c = s.camera;
  const Conditions& k = s.conditions;
  const SensorSettings& z = s.sensor;
  return {
      {"frame", s.frame},
      {"file", file},
      {"time", s.time},
      {"camera",
       {{"lat", s.geodetic.lat},
        {"lon", s.geodetic.lon},
        {"height", s.geodetic.height},
        {"east", c.position.x},
        {"north", c.position.y},
        {"up", c.position.z},
        {"heading", s.attitude.heading},
        {"pitch", s.attitude.pitch},
        {"roll", s.attitude.roll},
        {"fov_horizontal", 2.0 * std::atan(c.tan_half_h) / degrees},
        {"fov_vertical", 2.0 * std::atan(c.tan_half_v) / degrees},
        {"resolution", {c.width, c.height}}}},
      {"conditions",
       {{"day_night", k.day_night},
        {"illumination", {k.illumination.x, k.illumination.y, k.illumination.z}},
        {"illumination_strength", k.illumination_strength},
        {"fog", {{"tone", k.fog.tone}, {"half_distance", k.fog.half_distance}}},
        {"sky", k.sky_tone}}},
      {"sensor",
       {{"preset", z.preset},
        {"kernel", {{"width", z.kernel_width}, {"height", z.kernel_height}, {"weights", z.kernel}}},
        {"sensitivity", z.line_gains},
        {"noise_percent", z.noise_percent},
        {"gain", z.gain},
        {"brightness", z.brightness},
        {"bits", z.bits}}},
      {"seed", s.seed},
  };
}

}  // namespace aeoss
