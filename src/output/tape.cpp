#include "output/tape.hpp"

#include <fmt/format.h>

#include "output/atomic_file.hpp"
#include "output/image_encode.hpp"
#include "output/output.hpp"

namespace aeoss {

std::string tape_file_name(int frame, int frame_count) {
  return frame_file_name(frame, frame_count, ImageFormat::exr);
}

void write_tape_frame(const std::filesystem::path& file, const TapeFrame& f) {
  const int w = f.tone.width, h = f.tone.height;
  using codec::Sample;
  codec::Layout layout{w, h, {"Y", "Z", "id"}, {Sample::float32, Sample::float32, Sample::uint32},
                       1, {}};
  auto text = [&](const char* name, std::string value) {
    layout.attributes.push_back({name, std::move(value)});
  };
  auto number = [&](const char* name, double value) {
    layout.attributes.push_back({name, {}, static_cast<float>(value), true});
  };
  text("compression", "zip");
  text("DateTime", "");  // no wall-clock stamp (capDate): deterministic tapes
  text("aeoss:frame", frame_spec_json(f.spec).dump());
  text("aeoss:sequence", nlohmann::json{{"name", f.sequence.name},
                                        {"frame_count", f.sequence.frame_count},
                                        {"fps", f.sequence.fps}}
                             .dump());
  number("aeoss:time", f.spec.time);
  number("aeoss:lat", f.spec.geodetic.lat);
  number("aeoss:lon", f.spec.geodetic.lon);
  number("aeoss:height", f.spec.geodetic.height);
  number("aeoss:heading", f.spec.attitude.heading);
  number("aeoss:pitch", f.spec.attitude.pitch);
  number("aeoss:roll", f.spec.attitude.roll);
  number("aeoss:day_night", f.spec.conditions.day_night);
  number("aeoss:fog_half_distance", f.spec.conditions.fog.half_distance);
  // Interleaved in each channel's own type: float Y, float Z, uint32 id.
  struct Pixel {
    float y, z;
    std::uint32_t id;
  };
  static_assert(sizeof(Pixel) == 12);
  std::vector<Pixel> pixels(f.tone.size());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    pixels[i] = {f.tone.pixels[i], f.depth.pixels[i], f.face.pixels[i]};
  const std::vector<unsigned char> bytes = encode_image(file, layout, pixels.data());
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

TapeFrame read_tape_frame(const std::filesystem::path& file, bool images) {
  auto fail = [&](const std::string& what) { throw InputError({file.string()}, "", what); };
  std::string why;
  const auto in = codec::image_codec().open(file.string(), why);
  if (!in) fail("cannot read tape frame: " + why);
  const std::vector<std::string>& channels = in->channels();
  if (channels.size() != 3 || channels[0] != "Y" || channels[1] != "Z" || channels[2] != "id")
    fail("not a tape frame: expected channels Y, Z, id");
  TapeFrame f;
  try {
    f.spec = frame_spec_from_json(nlohmann::json::parse(in->text("aeoss:frame")));
    const auto seq = nlohmann::json::parse(in->text("aeoss:sequence"));
    f.sequence = {seq.at("name").get<std::string>(), seq.at("frame_count").get<int>(),
                  seq.at("fps").get<double>()};
  } catch (const std::exception& e) {
    fail(std::string(
             "not a tape frame: its aeoss:frame and aeoss:sequence attributes do not read: ") +
         e.what());
  }
  const int w = in->width(), h = in->height();
  if (w != f.spec.camera.width || h != f.spec.camera.height)
    fail("the tape frame's size does not match its camera");
  if (!images) return f;
  f.tone = ToneImage(w, h);
  f.depth = DepthImage(w, h);
  f.face = FaceIdImage(w, h);
  using codec::Sample;
  const bool ok = in->read(0, 1, Sample::float32, f.tone.pixels.data(), why) &&
                  in->read(1, 2, Sample::float32, f.depth.pixels.data(), why) &&
                  in->read(2, 3, Sample::uint32, f.face.pixels.data(), why);
  if (!ok) fail("cannot decode tape frame: " + why);
  return f;
}

}  // namespace aeoss
