#pragma once
/// Image files through OpenImageIO, loaded on first use.
///
/// OpenImageIO as Debian builds it brings some 260 shared libraries with it (OpenVDB,
/// DCMTK, GDCM, FFmpeg, GDAL, ...). Linked into the executable, they are loaded and
/// initialised by every run, whether it reads or writes an image through OpenImageIO or
/// not. The encoder and decoder therefore live in a module of their own
/// (`aeoss_image_codec`), opened with `dlopen` the first time `image_codec()` is called:
/// a render that writes PNG through libspng, as the default does, never loads it.
///
/// This header names no OpenImageIO type, so that what includes it does not depend on
/// OpenImageIO. The module never throws across its boundary: failures come back as
/// `false` or a null file, with the library's message in `error`.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aeoss::codec {

/// A channel's sample type, in the file and in memory.
enum class Sample : std::uint8_t { uint8, uint16, uint32, float32 };

/// An attribute of the file's header: text, or a number when `is_number`.
struct Attribute {
  std::string name;
  std::string text;
  float number = 0.0f;
  bool is_number = false;
};

/// What to write: the size, each channel's name and type, the depth channel's index
/// (-1: none) and the header's attributes, in order. The pixels are interleaved, each
/// channel in its own type; the format is chosen by the file name's extension.
struct Layout {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;
  std::vector<Sample> formats;
  int z_channel = -1;
  std::vector<Attribute> attributes;
};

/// An image file opened for reading.
class ImageFile {
 public:
  virtual ~ImageFile() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual const std::vector<std::string>& channels() const = 0;
  /// Channel `c`'s type as stored (uint32 also for any other integer wider than 16 bits,
  /// float32 for any other floating type).
  virtual Sample format(int c) const = 0;
  /// The attribute's text or number; empty or 0 when the file has none.
  virtual std::string text(const std::string& name) const = 0;
  virtual float number(const std::string& name) const = 0;
  /// Channels [first, end) of every pixel, converted to `as`, interleaved into `pixels`.
  /// False with `error` set when the file does not decode.
  virtual bool read(int first, int end, Sample as, void* pixels, std::string& error) = 0;
};

/// OpenImageIO's encoder and decoder.
class Codec {
 public:
  virtual ~Codec() = default;
  /// Encodes the image into `bytes` in memory, in the format `file`'s extension names
  /// (the file itself is not touched). False with `error` set on failure.
  virtual bool encode(const std::string& file, const Layout& layout, const void* pixels,
                      std::vector<unsigned char>& bytes, std::string& error) const = 0;
  /// Opens `file` for reading; null with `error` set when it cannot be opened.
  virtual std::unique_ptr<ImageFile> open(const std::string& file, std::string& error) const = 0;
};

/// The codec, its module loaded on the first call (thread-safe). Throws an `OutputError`
/// naming the module when it cannot be loaded.
const Codec& image_codec();

}  // namespace aeoss::codec

/// The module's one entry point, looked up by name with `dlsym`.
extern "C" const aeoss::codec::Codec* aeoss_image_codec_entry();
