#include "output/truth_image.hpp"

#include <OpenImageIO/imageio.h>

#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "output/oiio_encode.hpp"

namespace aeoss {

void write_truth_image(const std::filesystem::path& file, const TruthImage& t) {
  const int w = t.object.width, h = t.object.height;
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"object", "class", "Z"};
  spec.channelformats = {OIIO::TypeDesc::UINT, OIIO::TypeDesc::UINT, OIIO::TypeDesc::FLOAT};
  spec.z_channel = 2;
  spec.attribute("compression", "zip:1");
  spec.attribute("DateTime", "");  // no wall-clock stamp: deterministic files
  struct Pixel {
    std::uint32_t object, category;
    float z;
  };
  static_assert(sizeof(Pixel) == 12);
  std::vector<Pixel> pixels(t.object.size());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    pixels[i] = {t.object.pixels[i], t.category.pixels[i], t.range.pixels[i]};
  // Encoded in memory, then one checked atomic write (a full disk is seen).
  const std::vector<unsigned char> bytes =
      encode_with_oiio(file, spec, OIIO::TypeDesc::UNKNOWN, pixels.data());
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

TruthImage read_truth_image(const std::filesystem::path& file) {
  auto fail = [&](const std::string& what) { throw InputError({file.string()}, "", what); };
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) fail("cannot read truth image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels != 3) fail("not a truth image: expected channels object, class, Z");
  // OpenEXR stores channels sorted by name; find each by its name.
  int ch_object = -1, ch_class = -1, ch_z = -1;
  for (int c = 0; c < 3; ++c) {
    const std::string& n = spec.channelnames[static_cast<std::size_t>(c)];
    if (n == "object") ch_object = c;
    if (n == "class") ch_class = c;
    if (n == "Z") ch_z = c;
  }
  if (ch_object < 0 || ch_class < 0 || ch_z < 0)
    fail("not a truth image: expected channels object, class, Z");
  TruthImage t{Image<std::uint32_t>(spec.width, spec.height),
               Image<std::uint32_t>(spec.width, spec.height), DepthImage(spec.width, spec.height)};
  const bool ok =
      in->read_image(0, 0, ch_object, ch_object + 1, OIIO::TypeDesc::UINT,
                     t.object.pixels.data()) &&
      in->read_image(0, 0, ch_class, ch_class + 1, OIIO::TypeDesc::UINT,
                     t.category.pixels.data()) &&
      in->read_image(0, 0, ch_z, ch_z + 1, OIIO::TypeDesc::FLOAT, t.range.pixels.data());
  if (!ok) fail("cannot decode truth image: " + in->geterror());
  return t;
}

}  // namespace aeoss
