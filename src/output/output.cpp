#include "output/output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <system_error>

#include "output/atomic_file.hpp"
#include "output/image_encode.hpp"
#include "output/png.hpp"

namespace aeoss {

namespace {

int digits(int frame_count) {
  return std::max(4, static_cast<int>(std::to_string(frame_count).size()));
}

using json = nlohmann::json;

template <class Enum>
Enum enum_from(const json& j) {
  const std::string text = j.get<std::string>();
  if (const std::optional<Enum> value = value_named<Enum>(text)) return *value;
  throw std::invalid_argument("unknown value \"" + text + "\"");
}

}  // namespace

const ImageFormatEntry& format_entry(ImageFormat format) {
  for (const ImageFormatEntry& entry : image_formats)
    if (entry.value == format) return entry;
  throw std::logic_error("an image format without a row in the format table");
}

std::optional<ImageFormat> parse_image_format(std::string_view name) {
  return value_named<ImageFormat>(name);
}

std::string_view to_string(ImageFormat f) { return name_of(f); }

std::string_view extension(ImageFormat f) { return format_entry(f).extension; }

std::string frame_file_name(int frame, int frame_count, ImageFormat format) {
  return fmt::format("frame_{:0{}d}{}", frame, digits(frame_count), extension(format));
}

std::string frame_file_pattern(int frame_count, ImageFormat format) {
  return fmt::format("frame_%0{}d{}", digits(frame_count), extension(format));
}

std::optional<int> frame_number_of(const std::string& name, std::string_view only) {
  constexpr std::string_view prefix = "frame_";
  const auto dot = name.rfind('.');
  if (name.rfind(prefix, 0) != 0 || dot == std::string::npos || dot <= prefix.size())
    return std::nullopt;
  const std::string_view ext = std::string_view(name).substr(dot);
  if (!only.empty() && ext != only) return std::nullopt;
  if (only.empty() && std::none_of(std::begin(image_formats), std::end(image_formats),
                                   [&](const ImageFormatEntry& f) { return f.extension == ext; }))
    return std::nullopt;
  int frame = 0;
  for (std::size_t i = prefix.size(); i < dot; ++i) {
    if (name[i] < '0' || name[i] > '9' || frame > 100000000) return std::nullopt;
    frame = frame * 10 + (name[i] - '0');
  }
  return frame;
}

bool uses_image_codec(ImageFormat format) { return format_entry(format).extension != ".png"; }

void write_frame(const std::filesystem::path& file, const DisplayImage& image, ImageFormat format,
                 const std::string& description) {
  const ImageFormatEntry& entry = format_entry(format);
  const int w = image.levels.width, h = image.levels.height;
  codec::Sample type = codec::Sample::uint8;
  std::vector<std::uint8_t> u8;
  std::vector<std::uint16_t> u16;
  std::vector<float> f32;
  const void* data = nullptr;
  switch (entry.sample) {
    case SampleType::uint8:
      u8.resize(image.levels.size());
      for (std::size_t i = 0; i < u8.size(); ++i) u8[i] = image.display8(i);
      data = u8.data();
      break;
    case SampleType::uint16:
      type = codec::Sample::uint16;
      u16.resize(image.levels.size());
      for (std::size_t i = 0; i < u16.size(); ++i) u16[i] = image.display16(i);
      data = u16.data();
      break;
    case SampleType::float32: {
      type = codec::Sample::float32;
      f32.resize(image.levels.size());
      const auto top = static_cast<float>((1u << image.bits) - 1u);
      for (std::size_t i = 0; i < f32.size(); ++i)
        f32[i] = static_cast<float>(image.levels.pixels[i]) / top;
      data = f32.data();
      break;
    }
  }
  if (!uses_image_codec(format)) {
    std::vector<unsigned char> png;
    try {
      png = entry.sample == SampleType::uint8 ? encode_png(u8.data(), w, h, description)
                                              : encode_png(u16.data(), w, h, description);
    } catch (const std::exception& e) {
      throw OutputError(fmt::format("{}: cannot write: {}", file.string(), e.what()));
    }
    write_bytes_atomically(file, png.data(), png.size());
    return;
  }
  codec::Layout layout{w, h, {"Y"}, {type}, -1, {}};
  if (!description.empty()) layout.attributes.push_back({"ImageDescription", description});
  // OpenImageIO stamps TIFF and EXR files with the wall-clock time unless DateTime is
  // given; an empty one keeps a file a function of its frame alone (deterministic).
  layout.attributes.push_back({"DateTime", ""});
  layout.attributes.push_back({"compression", std::string(entry.compression)});
  const std::vector<unsigned char> bytes = encode_image(file, layout, data);
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

std::vector<unsigned char> encode_image(const std::filesystem::path& file,
                                        const codec::Layout& layout, const void* pixels) {
  std::vector<unsigned char> bytes;
  std::string why;
  if (!codec::image_codec().encode(file.string(), layout, pixels, bytes, why))
    throw OutputError(fmt::format("{}: cannot write: {}", file.string(), why));
  return bytes;
}

void write_png8(const std::filesystem::path& file, const DisplayImage& image) {
  write_frame(file, image, ImageFormat::png8);
}

void create_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot create: {}", folder.string(), ec.message()));
}

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  write_bytes_atomically(file, text.data(), text.size());
}

std::string read_description(const std::filesystem::path& file) {
  std::string why;
  const auto in = codec::image_codec().open(file.string(), why);
  return in ? in->text("ImageDescription") : std::string();
}

bool frame_is_valid(const std::filesystem::path& file, int width, int height,
                    const std::string& description) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  std::string why;
  const auto in = codec::image_codec().open(file.string(), why);
  if (!in) return false;
  if (in->width() != width || in->height() != height || in->channels().size() != 1) return false;
  if (in->text("ImageDescription") != description) return false;
  // Decode every pixel: a truncated or corrupt file fails here.
  std::vector<float> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  return in->read(0, 1, codec::Sample::float32, pixels.data(), why);
}

Image<float> read_grey(const std::filesystem::path& file) {
  std::string why;
  const auto in = codec::image_codec().open(file.string(), why);
  if (!in) throw InputError({file.string()}, "", "cannot read image: " + why);
  Image<float> image(in->width(), in->height());
  if (!in->read(0, 1, codec::Sample::float32, image.pixels.data(), why))
    throw InputError({file.string()}, "", "cannot decode image: " + why);
  // Integer formats read as 0–1; an EXR display frame is stored as 0–1 too.
  for (float& v : image.pixels) v *= 255.0f;
  return image;
}

json sensor_json(const SensorSettings& z) {
  const TransferFunction& t = z.transfer;
  json kernel = {{"kind", to_string(t.kind)}};
  if (t.kind == KernelKind::gaussian)
    kernel["gaussian_arcmin"] = {t.gaussian_width_arcmin, t.gaussian_height_arcmin};
  else
    kernel.update({{"width", t.width}, {"height", t.height}});
  if (t.kind == KernelKind::weights) kernel["weights"] = t.weights;
  return {{"preset", z.preset},
          {"kernel", kernel},
          {"sensitivity", z.line_gains},
          {"column_sensitivity", z.column_gains},
          {"noise_percent", z.noise_percent},
          {"noise_model", to_string(z.noise_model)},
          {"noise_shape", to_string(z.noise_shape)},
          {"gain", z.gain},
          {"brightness", z.brightness},
          {"auto_gain",
           {{"enabled", z.auto_gain.enabled},
            {"window", z.auto_gain.window},
            {"percentiles", {z.auto_gain.low_percent, z.auto_gain.high_percent}}}},
          {"polarity", to_string(z.polarity)},
          {"bits", z.bits}};
}

SensorSettings sensor_from_json(const json& j) {
  SensorSettings z;
  z.preset = j.at("preset").get<std::string>();
  const json& k = j.at("kernel");
  z.transfer.kind = enum_from<KernelKind>(k.at("kind"));
  if (z.transfer.kind == KernelKind::gaussian) {
    z.transfer.gaussian_width_arcmin = k.at("gaussian_arcmin").at(0).get<double>();
    z.transfer.gaussian_height_arcmin = k.at("gaussian_arcmin").at(1).get<double>();
  } else {
    z.transfer.width = k.at("width").get<int>();
    z.transfer.height = k.at("height").get<int>();
  }
  if (z.transfer.kind == KernelKind::weights)
    z.transfer.weights = k.at("weights").get<std::vector<double>>();
  z.line_gains = j.at("sensitivity").get<std::vector<double>>();
  z.column_gains = j.at("column_sensitivity").get<std::vector<double>>();
  z.noise_percent = j.at("noise_percent").get<double>();
  z.noise_model = enum_from<NoiseModel>(j.at("noise_model"));
  z.noise_shape = enum_from<NoiseShape>(j.at("noise_shape"));
  z.gain = j.at("gain").get<double>();
  z.brightness = j.at("brightness").get<double>();
  const json& a = j.at("auto_gain");
  z.auto_gain.enabled = a.at("enabled").get<bool>();
  z.auto_gain.window = a.at("window").get<int>();
  z.auto_gain.low_percent = a.at("percentiles").at(0).get<double>();
  z.auto_gain.high_percent = a.at("percentiles").at(1).get<double>();
  z.polarity = enum_from<Polarity>(j.at("polarity"));
  z.bits = j.at("bits").get<int>();
  return z;
}

json frame_spec_json(const FrameSpec& s) {
  const Camera& c = s.camera;
  const Conditions& k = s.conditions;
  json axes = json::array();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) axes.push_back(c.axes[col][row]);
  return {{"frame", s.frame},
          {"time", s.time},
          {"geodetic", {s.geodetic.lat, s.geodetic.lon, s.geodetic.height}},
          {"camera",
           {{"position", {c.position.x, c.position.y, c.position.z}},
            {"axes", axes},
            {"tan_half", {c.tan_half_h, c.tan_half_v}},
            {"resolution", {c.width, c.height}},
            {"near", c.near}}},
          {"attitude", {s.attitude.heading, s.attitude.pitch, s.attitude.roll}},
          {"conditions",
           {{"day_night", k.day_night},
            {"illumination", {k.illumination.x, k.illumination.y, k.illumination.z}},
            {"illumination_strength", k.illumination_strength},
            {"fog", {k.fog.tone, k.fog.half_distance}},
            {"sky", k.sky_tone}}},
          {"sensor", sensor_json(s.sensor)},
          {"seed", s.seed}};
}

FrameSpec frame_spec_from_json(const json& j) {
  FrameSpec s;
  s.frame = j.at("frame").get<int>();
  s.time = j.at("time").get<double>();
  const json& g = j.at("geodetic");
  s.geodetic = {g.at(0).get<double>(), g.at(1).get<double>(), g.at(2).get<double>()};
  const json& c = j.at("camera");
  for (int i = 0; i < 3; ++i)
    s.camera.position[i] = c.at("position").at(static_cast<std::size_t>(i)).get<double>();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      s.camera.axes[col][row] =
          c.at("axes").at(static_cast<std::size_t>(col * 3 + row)).get<double>();
  s.camera.tan_half_h = c.at("tan_half").at(0).get<double>();
  s.camera.tan_half_v = c.at("tan_half").at(1).get<double>();
  s.camera.width = c.at("resolution").at(0).get<int>();
  s.camera.height = c.at("resolution").at(1).get<int>();
  s.camera.near = c.at("near").get<double>();
  const json& a = j.at("attitude");
  s.attitude = {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
  const json& k = j.at("conditions");
  s.conditions.day_night = k.at("day_night").get<double>();
  for (int i = 0; i < 3; ++i)
    s.conditions.illumination[i] =
        k.at("illumination").at(static_cast<std::size_t>(i)).get<double>();
  s.conditions.illumination_strength = k.at("illumination_strength").get<double>();
  s.conditions.fog = {k.at("fog").at(0).get<double>(), k.at("fog").at(1).get<double>()};
  s.conditions.sky_tone = k.at("sky").get<double>();
  s.sensor = sensor_from_json(j.at("sensor"));
  s.seed = j.at("seed").get<std::uint64_t>();
  return s;
}

json frame_record(const FrameSpec& s, const std::string& file) {
  const Camera& c = s.camera;
  const Conditions& k = s.conditions;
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
      {"sensor", sensor_json(s.sensor)},
      {"seed", s.seed},
  };
}

}  // namespace aeoss
