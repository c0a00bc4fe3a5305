#include "output/tape.hpp"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "output/atomic_file.hpp"
#include "output/oiio_encode.hpp"
#include "output/output.hpp"

namespace aeoss {

std::string tape_file_name(int frame, int frame_count) {
  return frame_file_name(frame, frame_count, ImageFormat::exr);
}

void write_tape_frame(const std::filesystem::path& file, const TapeFrame& f) {
  const int w = f.tone.width, h = f.tone.height;
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Y", "Z", "id"};
  spec.channelformats = {OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::UINT};
  spec.z_channel = 1;
  spec.attribute("compression", "zip");
  spec.attribute("DateTime", "");  // no wall-clock stamp (capDate): deterministic tapes
  spec.attribute("aeoss:frame", frame_spec_json(f.spec).dump());
  spec.attribute("aeoss:sequence", nlohmann::json{{"name", f.sequence.name},
                                                  {"frame_count", f.sequence.frame_count},
                                                  {"fps", f.sequence.fps}}
                                       .dump());
  spec.attribute("aeoss:time", static_cast<float>(f.spec.time));
  spec.attribute("aeoss:lat", static_cast<float>(f.spec.geodetic.lat));
  spec.attribute("aeoss:lon", static_cast<float>(f.spec.geodetic.lon));
  spec.attribute("aeoss:height", static_cast<float>(f.spec.geodetic.height));
  spec.attribute("aeoss:heading", static_cast<float>(f.spec.attitude.heading));
  spec.attribute("aeoss:pitch", static_cast<float>(f.spec.attitude.pitch));
  spec.attribute("aeoss:roll", static_cast<float>(f.spec.attitude.roll));
  spec.attribute("aeoss:day_night", static_cast<float>(f.spec.conditions.day_night));
  spec.attribute("aeoss:fog_half_distance",
                 static_cast<float>(f.spec.conditions.fog.half_distance));
  // Interleaved in each channel's own type: float Y, float Z, uint32 id.
  struct Pixel {
    float y, z;
    std::uint32_t id;
  };
  static_assert(sizeof(Pixel) == 12);
  std::vector<Pixel> pixels(f.tone.size());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    pixels[i] = {f.tone.pixels[i], f.depth.pixels[i], f.face.pixels[i]};
  const std::vector<unsigned char> bytes =
      encode_with_oiio(file, spec, OIIO::TypeDesc::UNKNOWN, pixels.data());
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

TapeFrame read_tape_frame(const std::filesystem::path& file, bool images) {
  auto fail = [&](const std::string& what) { throw InputError({file.string()}, "", what); };
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) fail("cannot read tape frame: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels != 3 || spec.channelnames[0] != "Y" || spec.channelnames[1] != "Z" ||
      spec.channelnames[2] != "id")
    fail("not a tape frame: expected channels Y, Z, id");
  TapeFrame f;
  try {
    f.spec = frame_spec_from_json(nlohmann::json::parse(spec.get_string_attribute("aeoss:frame")));
    const auto seq = nlohmann::json::parse(spec.get_string_attribute("aeoss:sequence"));
    f.sequence = {seq.at("name").get<std::string>(), seq.at("frame_count").get<int>(),
                  seq.at("fps").get<double>()};
  } catch (const std::exception& e) {
    fail(std::string(
             "not a tape frame: its aeoss:frame and aeoss:sequence attributes do not read: ") +
         e.what());
  }
  if (spec.width != f.spec.camera.width || spec.height != f.spec.camera.height)
    fail("the tape frame's size does not match its camera");
  if (!images) return f;
  f.tone = ToneImage(spec.width, spec.height);
  f.depth = DepthImage(spec.width, spec.height);
  f.face = FaceIdImage(spec.width, spec.height);
  const bool ok = in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, f.tone.pixels.data()) &&
                  in->read_image(0, 0, 1, 2, OIIO::TypeDesc::FLOAT, f.depth.pixels.data()) &&
                  in->read_image(0, 0, 2, 3, OIIO::TypeDesc::UINT, f.face.pixels.data());
  if (!ok) fail("cannot decode tape frame: " + in->geterror());
  return f;
}

}  // namespace aeoss
