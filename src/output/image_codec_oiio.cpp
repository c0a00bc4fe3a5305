// The `aeoss_image_codec` module: `Codec` and `ImageFile` (output/image_codec.hpp) on
// OpenImageIO. Loaded with dlopen by output/image_codec.cpp; nothing here throws across
// the module's boundary.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <exception>

#include "output/image_codec.hpp"

namespace aeoss::codec {

namespace {

OIIO::TypeDesc type_of(Sample s) {
  switch (s) {
    case Sample::uint8:
      return OIIO::TypeDesc::UINT8;
    case Sample::uint16:
      return OIIO::TypeDesc::UINT16;
    case Sample::uint32:
      return OIIO::TypeDesc::UINT;
    case Sample::float32:
      break;
  }
  return OIIO::TypeDesc::FLOAT;
}

Sample sample_of(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8 || t == OIIO::TypeDesc::INT8) return Sample::uint8;
  if (t == OIIO::TypeDesc::UINT16 || t == OIIO::TypeDesc::INT16) return Sample::uint16;
  if (t.basetype == OIIO::TypeDesc::FLOAT || t.basetype == OIIO::TypeDesc::HALF ||
      t.basetype == OIIO::TypeDesc::DOUBLE)
    return Sample::float32;
  return Sample::uint32;
}

class OiioFile final : public ImageFile {
 public:
  explicit OiioFile(std::unique_ptr<OIIO::ImageInput> in) : in_(std::move(in)) {
    const OIIO::ImageSpec& spec = in_->spec();
    channels_.assign(spec.channelnames.begin(), spec.channelnames.end());
    channels_.resize(static_cast<std::size_t>(spec.nchannels));
  }
  int width() const override { return in_->spec().width; }
  int height() const override { return in_->spec().height; }
  const std::vector<std::string>& channels() const override { return channels_; }
  Sample format(int c) const override { return sample_of(in_->spec().channelformat(c)); }
  std::string text(const std::string& name) const override {
    return in_->spec().get_string_attribute(name);
  }
  float number(const std::string& name) const override {
    return in_->spec().get_float_attribute(name);
  }
  bool read(int first, int end, Sample as, void* pixels, std::string& error) override {
    try {
      if (in_->read_image(0, 0, first, end, type_of(as), pixels)) return true;
      error = in_->geterror();
    } catch (const std::exception& e) {
      error = e.what();
    }
    return false;
  }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  std::vector<std::string> channels_;
};

class OiioCodec final : public Codec {
 public:
  bool encode(const std::string& file, const Layout& layout, const void* pixels,
              std::vector<unsigned char>& bytes, std::string& error) const override {
    try {
      const int n = static_cast<int>(layout.channels.size());
      bool one_type = true;
      for (Sample s : layout.formats) one_type = one_type && s == layout.formats.front();
      OIIO::ImageSpec spec(layout.width, layout.height, n, type_of(layout.formats.front()));
      spec.channelnames = layout.channels;
      if (!one_type)
        for (Sample s : layout.formats) spec.channelformats.push_back(type_of(s));
      spec.z_channel = layout.z_channel;
      for (const Attribute& a : layout.attributes) {
        if (a.is_number)
          spec.attribute(a.name, a.number);
        else
          spec.attribute(a.name, a.text);
      }
      // Encoded in memory, so that the caller writes the file in one checked write
      // (OpenImageIO's own file writes do not all report a full disk).
      bytes.clear();
      OIIO::Filesystem::IOVecOutput memory(bytes);
      auto out = OIIO::ImageOutput::create(file);
      bool ok = out && out->set_ioproxy(&memory) && out->open(file, spec) &&
                out->write_image(one_type ? spec.format : OIIO::TypeDesc::UNKNOWN, pixels);
      if (out) ok = out->close() && ok;
      // libtiff reports a harmless Exif-directory message on every file; only `ok` counts.
      const std::string why = out ? out->geterror() : OIIO::geterror();
      if (ok) return true;
      error = why;
    } catch (const std::exception& e) {
      error = e.what();
    }
    return false;
  }

  std::unique_ptr<ImageFile> open(const std::string& file, std::string& error) const override {
    try {
      auto in = OIIO::ImageInput::open(file);
      if (in) return std::make_unique<OiioFile>(std::move(in));
      error = OIIO::geterror();
    } catch (const std::exception& e) {
      error = e.what();
    }
    return nullptr;
  }
};

}  // namespace

}  // namespace aeoss::codec

extern "C" __attribute__((visibility("default"))) const aeoss::codec::Codec*
aeoss_image_codec_entry() {
  static const aeoss::codec::OiioCodec codec;
  return &codec;
}
