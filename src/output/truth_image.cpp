#include "output/truth_image.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>

#include <bit>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "output/image_codec.hpp"

namespace aeoss {

namespace {

/// Bytes not zeroed when the buffer grows: every one is written before it is read.
using Bytes = std::vector<char, DefaultInitAllocator<char>>;

/// OpenEXR's output stream into a byte buffer kept per thread (a frame's few MB are
/// not allocated, faulted in and freed again for every frame). The buffer's size is
/// the furthest byte written: OpenEXR seeks back to fill in the line offset table.
class MemoryStream final : public Imf::OStream {
 public:
  explicit MemoryStream(Bytes& bytes) : Imf::OStream("memory"), bytes_(bytes) { bytes_.clear(); }
  void write(const char c[], int n) override {
    const auto count = static_cast<std::size_t>(n);
    if (at_ + count > bytes_.size()) bytes_.resize(at_ + count);
    std::memcpy(bytes_.data() + at_, c, count);
    at_ += count;
  }
  std::uint64_t tellp() override { return at_; }
  void seekp(std::uint64_t position) override { at_ = static_cast<std::size_t>(position); }

 private:
  Bytes& bytes_;
  std::size_t at_ = 0;
};

Imf::Compression exr_compression(TruthCompression c) {
  switch (c) {
    case TruthCompression::none:
      return Imf::NO_COMPRESSION;
    case TruthCompression::rle:
      return Imf::RLE_COMPRESSION;
    case TruthCompression::zips:
      return Imf::ZIPS_COMPRESSION;
    case TruthCompression::zip:
      return Imf::ZIP_COMPRESSION;
    case TruthCompression::piz:
      return Imf::PIZ_COMPRESSION;
  }
  return Imf::NO_COMPRESSION;
}

/// The file without compression, byte for byte as OpenEXR 3 writes it (the test
/// compares the two), built straight from the images: OpenEXR's element-by-element copy
/// out of the frame buffer took more time than the rest of the write. Layout: the magic
/// number and version 2 (single-part scan lines, short names); the header's attributes
/// in name order, then a 0 byte; one 64-bit offset per line; each line a chunk of its y,
/// its byte count and its rows of the channels in name order (Z, class, object).
/// Little-endian throughout, as the machine's own order (checked where it is called).
void encode_uncompressed(const Image<std::uint32_t>& object, const Image<std::uint32_t>& category,
                         const DepthImage& range, Bytes& out) {
  const int w = object.width, h = object.height;
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  out.clear();
  auto put = [&](const void* data, std::size_t size) {
    const auto* c = static_cast<const char*>(data);
    out.insert(out.end(), c, c + size);
  };
  auto put_i32 = [&](std::int32_t v) { put(&v, 4); };
  auto put_name = [&](std::string_view s) { put(s.data(), s.size()), out.push_back('\0'); };
  auto attribute = [&](std::string_view name, std::string_view type, std::int32_t size) {
    put_name(name), put_name(type), put_i32(size);
  };
  const unsigned char magic[] = {0x76, 0x2f, 0x31, 0x01};
  put(magic, 4), put_i32(2);
  // chlist: per channel its name, pixel type (0 uint, 2 float), pLinear and three
  // reserved bytes, x and y sampling; then a 0 byte.
  const std::pair<std::string_view, std::int32_t> channels[] = {
      {"Z", 2}, {"class", 0}, {"object", 0}};
  std::int32_t list = 1;
  for (const auto& c : channels) list += static_cast<std::int32_t>(c.first.size()) + 1 + 16;
  attribute("channels", "chlist", list);
  for (const auto& [name, type] : channels) {
    put_name(name), put_i32(type), put_i32(0), put_i32(1), put_i32(1);
  }
  out.push_back('\0');
  attribute("compression", "compression", 1), out.push_back('\0');  // NO_COMPRESSION
  for (const std::string_view window : {"dataWindow", "displayWindow"}) {
    attribute(window, "box2i", 16), put_i32(0), put_i32(0), put_i32(w - 1), put_i32(h - 1);
  }
  attribute("lineOrder", "lineOrder", 1), out.push_back('\0');  // INCREASING_Y
  const float one = 1.0f, zero = 0.0f;
  attribute("pixelAspectRatio", "float", 4), put(&one, 4);
  attribute("screenWindowCenter", "v2f", 8), put(&zero, 4), put(&zero, 4);
  attribute("screenWindowWidth", "float", 4), put(&one, 4);
  out.push_back('\0');
  const std::size_t table = out.size();
  const std::size_t chunk = 8 + 3 * row;
  const auto lines = static_cast<std::size_t>(h);
  out.resize(table + 8 * lines + chunk * lines);
  char* at = out.data() + table;
  for (std::size_t y = 0; y < lines; ++y) {
    const std::uint64_t offset = table + 8 * lines + chunk * y;
    std::memcpy(at + 8 * y, &offset, 8);
  }
  at += 8 * lines;
  const auto size = static_cast<std::int32_t>(3 * row);
  for (int y = 0; y < h; ++y, at += chunk) {
    std::memcpy(at, &y, 4);
    std::memcpy(at + 4, &size, 4);
    std::memcpy(at + 8, range.row(y), row);
    std::memcpy(at + 8 + row, category.row(y), row);
    std::memcpy(at + 8 + 2 * row, object.row(y), row);
  }
}

}  // namespace

void write_truth_image(const std::filesystem::path& file, const Image<std::uint32_t>& object,
                       const Image<std::uint32_t>& category, const DepthImage& range,
                       TruthCompression compression) {
  const int w = object.width, h = object.height;
  if (category.width != w || category.height != h || range.width != w || range.height != h)
    throw std::logic_error("write_truth_image: images of different sizes");
  thread_local Bytes bytes;
  if (compression == TruthCompression::none && std::endian::native == std::endian::little) {
    encode_uncompressed(object, category, range, bytes);
    write_bytes_atomically(file, bytes.data(), bytes.size());
    return;
  }
  try {
    Imf::Header header(w, h);
    header.compression() = exr_compression(compression);
    header.zipCompressionLevel() = 1;
    header.channels().insert("object", Imf::Channel(Imf::UINT));
    header.channels().insert("class", Imf::Channel(Imf::UINT));
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    // Slices straight from the images: no interleaved copy.
    auto slice = [&](Imf::PixelType type, const void* data, std::size_t size) {
      return Imf::Slice(type, static_cast<char*>(const_cast<void*>(data)), size,
                        size * static_cast<std::size_t>(w));
    };
    Imf::FrameBuffer frame;
    frame.insert("object", slice(Imf::UINT, object.pixels.data(), sizeof(std::uint32_t)));
    frame.insert("class", slice(Imf::UINT, category.pixels.data(), sizeof(std::uint32_t)));
    frame.insert("Z", slice(Imf::FLOAT, range.pixels.data(), sizeof(float)));
    MemoryStream stream(bytes);
    {
      // No OpenEXR worker threads: frames are already written in parallel.
      Imf::OutputFile out(stream, header, 0);
      out.setFrameBuffer(frame);
      out.writePixels(h);
    }  // the line offset table is written at the close
  } catch (const std::exception& e) {
    throw OutputError(file.string() + ": cannot encode the truth image: " + e.what());
  }
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

TruthImage read_truth_image(const std::filesystem::path& file) {
  auto fail = [&](const std::string& what) { throw InputError({file.string()}, "", what); };
  std::string why;
  const auto in = codec::image_codec().open(file.string(), why);
  if (!in) fail("cannot read truth image: " + why);
  const std::vector<std::string>& channels = in->channels();
  if (channels.size() != 3) fail("not a truth image: expected channels object, class, Z");
  // OpenEXR stores channels sorted by name; find each by its name.
  int ch_object = -1, ch_class = -1, ch_z = -1;
  for (int c = 0; c < 3; ++c) {
    const std::string& n = channels[static_cast<std::size_t>(c)];
    if (n == "object") ch_object = c;
    if (n == "class") ch_class = c;
    if (n == "Z") ch_z = c;
  }
  if (ch_object < 0 || ch_class < 0 || ch_z < 0)
    fail("not a truth image: expected channels object, class, Z");
  const int w = in->width(), h = in->height();
  TruthImage t{Image<std::uint32_t>(w, h), Image<std::uint32_t>(w, h), DepthImage(w, h)};
  using codec::Sample;
  const bool ok = in->read(ch_object, ch_object + 1, Sample::uint32, t.object.pixels.data(), why) &&
                  in->read(ch_class, ch_class + 1, Sample::uint32, t.category.pixels.data(), why) &&
                  in->read(ch_z, ch_z + 1, Sample::float32, t.range.pixels.data(), why);
  if (!ok) fail("cannot decode truth image: " + why);
  return t;
}

}  // namespace aeoss
