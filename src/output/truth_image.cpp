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
#include "output/zlib_stream.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace aeoss {

namespace {

/// Bytes not zeroed when the buffer grows: every one is written before it is read.
using Bytes = std::vector<char, DefaultInitAllocator<char>>;

/// OpenEXR's output stream into a byte buffer (frame_bytes). The buffer's size is the
/// furthest byte written: OpenEXR seeks back to fill in the line offset table.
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
    case TruthCompression::runs:
      return Imf::ZIP_COMPRESSION;
    case TruthCompression::piz:
      return Imf::PIZ_COMPRESSION;
  }
  return Imf::NO_COMPRESSION;
}

void put(Bytes& out, const void* data, std::size_t size) {
  const auto* c = static_cast<const char*>(data);
  out.insert(out.end(), c, c + size);
}
void put_i32(Bytes& out, std::int32_t v) { put(out, &v, 4); }

/// The magic number, version 2 (single-part scan lines, short names) and the header:
/// its attributes in name order, then a 0 byte, as OpenEXR 3 writes them. `compression`
/// is OpenEXR's number for it (0 none, 3 zip). Little-endian throughout, as the
/// machine's own order (checked where it is called).
void put_header(Bytes& out, int w, int h, std::uint8_t compression) {
  auto put_name = [&](std::string_view s) { put(out, s.data(), s.size()), out.push_back('\0'); };
  auto attribute = [&](std::string_view name, std::string_view type, std::int32_t size) {
    put_name(name), put_name(type), put_i32(out, size);
  };
  const unsigned char magic[] = {0x76, 0x2f, 0x31, 0x01};
  put(out, magic, 4), put_i32(out, 2);
  // chlist: per channel its name, pixel type (0 uint, 2 float), pLinear and three
  // reserved bytes, x and y sampling; then a 0 byte.
  const std::pair<std::string_view, std::int32_t> channels[] = {
      {"Z", 2}, {"class", 0}, {"object", 0}};
  std::int32_t list = 1;
  for (const auto& c : channels) list += static_cast<std::int32_t>(c.first.size()) + 1 + 16;
  attribute("channels", "chlist", list);
  for (const auto& [name, type] : channels) {
    put_name(name), put_i32(out, type), put_i32(out, 0), put_i32(out, 1), put_i32(out, 1);
  }
  out.push_back('\0');
  attribute("compression", "compression", 1), out.push_back(static_cast<char>(compression));
  for (const std::string_view window : {"dataWindow", "displayWindow"}) {
    attribute(window, "box2i", 16), put_i32(out, 0), put_i32(out, 0), put_i32(out, w - 1),
        put_i32(out, h - 1);
  }
  attribute("lineOrder", "lineOrder", 1), out.push_back('\0');  // INCREASING_Y
  const float one = 1.0f, zero = 0.0f;
  attribute("pixelAspectRatio", "float", 4), put(out, &one, 4);
  attribute("screenWindowCenter", "v2f", 8), put(out, &zero, 4), put(out, &zero, 4);
  attribute("screenWindowWidth", "float", 4), put(out, &one, 4);
  out.push_back('\0');
}

/// Line y's rows of the channels in name order (Z, class, object), as they are;
/// `values` a line's worth of room (the file's rows need not be aligned).
void put_lines(Bytes& out, const IdRuns& ids, const DepthImage& range, int y,
               std::vector<std::uint32_t>& values) {
  const std::size_t row = static_cast<std::size_t>(ids.width) * 4;
  put(out, range.row(y), row);
  values.resize(static_cast<std::size_t>(ids.width));
  for (std::uint32_t IdRuns::Run::*id : {&IdRuns::Run::category, &IdRuns::Run::object}) {
    for (std::size_t r = ids.line[static_cast<std::size_t>(y)];
         r < ids.line[static_cast<std::size_t>(y) + 1]; ++r)
      std::fill(values.begin() + ids.runs[r].first, values.begin() + ids.end(y, r),
                ids.runs[r].*id);
    put(out, values.data(), row);
  }
}

/// The file without compression, byte for byte as OpenEXR 3 writes it (the test
/// compares the two), built straight from the images: OpenEXR's element-by-element copy
/// out of the frame buffer took more time than the rest of the write. After the header,
/// one 64-bit offset per line; each line a chunk of its y, its byte count and its rows.
void encode_uncompressed(const IdRuns& ids, const DepthImage& range, Bytes& out) {
  const int w = ids.width, h = ids.height;
  std::vector<std::uint32_t> values;
  const std::size_t chunk = 8 + 12 * static_cast<std::size_t>(w);
  const auto lines = static_cast<std::size_t>(h);
  out.clear();
  put_header(out, w, h, 0);
  const std::size_t table = out.size();
  out.reserve(table + (8 + chunk) * lines);
  for (std::size_t y = 0; y < lines; ++y) {
    const std::uint64_t offset = table + 8 * lines + chunk * y;
    put(out, &offset, 8);
  }
  for (int y = 0; y < h; ++y) {
    put_i32(out, y), put_i32(out, static_cast<std::int32_t>(chunk - 8));
    put_lines(out, ids, range, y, values);
  }
}

/// One half of a row in OpenEXR's zip layout: of each 32-bit value, bytes 0 and 2
/// (`half` 0) or bytes 1 and 3 (`half` 1), after the predictor (each byte minus the one
/// before it in the chunk, plus 128; `previous` is that byte, updated). 2·n bytes.
#if defined(__x86_64__)
/// predicted_half's values j, j + 16, … while 16 are left, with AVX2 (32 bytes a step).
__attribute__((target("avx2"))) void predicted_half_avx2(const unsigned char* bytes, int n,
                                                         int half, std::uint8_t& previous,
                                                         std::uint8_t* out, int& j) {
  const __m256i low = _mm256_set1_epi16(0x00ff), bias = _mm256_set1_epi8(static_cast<char>(-128));
  __m256i before = _mm256_set1_epi8(static_cast<char>(previous));  // (its last byte counts)
  const int first = j;
  for (; j + 16 <= n; j += 16) {
    __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + 4 * j));
    __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + 4 * j + 32));
    if (half == 1) {
      a = _mm256_srli_epi16(a, 8);
      b = _mm256_srli_epi16(b, 8);
    } else {
      a = _mm256_and_si256(a, low);
      b = _mm256_and_si256(b, low);
    }
    // Packed within each 128-bit lane (a₀ b₀ | a₁ b₁), then put in order (a₀ a₁ b₀ b₁).
    const __m256i t = _mm256_permute4x64_epi64(_mm256_packus_epi16(a, b), 0xD8);
    // Each byte's predecessor: t shifted up one byte, the last of `before` first.
    const __m256i shifted = _mm256_alignr_epi8(t, _mm256_permute2x128_si256(before, t, 0x21), 15);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 2 * j),
                        _mm256_add_epi8(_mm256_sub_epi8(t, shifted), bias));
    before = t;
  }
  if (j > first) previous = static_cast<std::uint8_t>(_mm256_extract_epi8(before, 31));
}
#endif

void predicted_half(const void* data, int n, int half, std::uint8_t& previous, std::uint8_t* out) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  int j = 0;
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) predicted_half_avx2(bytes, n, half, previous, out, j);  // then fewer than 16
#endif
#if defined(__SSE2__)
  const __m128i low = _mm_set1_epi16(0x00ff), bias = _mm_set1_epi8(static_cast<char>(-128));
  __m128i before = _mm_slli_si128(_mm_cvtsi32_si128(previous), 15);
  const int first = j;
  for (; j + 8 <= n; j += 8) {
    __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + 4 * j));
    __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(bytes + 4 * j + 16));
    if (half == 1) {
      a = _mm_srli_epi16(a, 8);
      b = _mm_srli_epi16(b, 8);
    } else {
      a = _mm_and_si128(a, low);
      b = _mm_and_si128(b, low);
    }
    const __m128i t = _mm_packus_epi16(a, b);  // the 16 bytes in order
    const __m128i shifted = _mm_or_si128(_mm_slli_si128(t, 1), _mm_srli_si128(before, 15));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 2 * j),
                     _mm_add_epi8(_mm_sub_epi8(t, shifted), bias));
    before = t;
  }
  if (j > first)
    previous = static_cast<std::uint8_t>(_mm_cvtsi128_si32(_mm_srli_si128(before, 15)));
#endif
  const unsigned shift = 8u * static_cast<unsigned>(half);
  for (; j < n; ++j) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes + 4 * j, 4);
    const auto t0 = static_cast<std::uint8_t>(v >> shift);
    const auto t1 = static_cast<std::uint8_t>(v >> (16 + shift));
    out[2 * j] = static_cast<std::uint8_t>(t0 - previous + 128);
    out[2 * j + 1] = static_cast<std::uint8_t>(t1 - t0 + 128);
    previous = t1;
  }
}

/// One half of an id row (see predicted_half) from its runs: a run of n values whose
/// half-bytes are (p, q) gives p − previous + 128, q − p + 128, then the pair
/// p − q + 128, q − p + 128 n − 1 times, so three literals and a repeat of the last two
/// bytes. Neighbouring runs with the same half-bytes are one run here.
void id_half(const IdRuns& ids, int y, std::uint32_t IdRuns::Run::*id, int half,
             std::uint8_t& previous, ZlibWriter& z) {
  const unsigned shift = 8u * static_cast<unsigned>(half);
  const std::size_t last = ids.line[static_cast<std::size_t>(y) + 1];
  for (std::size_t r = ids.line[static_cast<std::size_t>(y)]; r < last;) {
    const std::uint32_t v = ids.runs[r].*id;
    const auto p = static_cast<std::uint8_t>(v >> shift);
    const auto q = static_cast<std::uint8_t>(v >> (16 + shift));
    const int start = ids.runs[r].first;
    for (++r; r < last; ++r) {
      const std::uint32_t u = ids.runs[r].*id;
      if (static_cast<std::uint8_t>(u >> shift) != p ||
          static_cast<std::uint8_t>(u >> (16 + shift)) != q)
        break;
    }
    const int end = r < last ? ids.runs[r].first : ids.width;
    const auto count = static_cast<std::size_t>(end - start);
    const std::uint8_t first[3] = {static_cast<std::uint8_t>(p - previous + 128),
                                   static_cast<std::uint8_t>(q - p + 128),
                                   static_cast<std::uint8_t>(p - q + 128)};
    z.literals(first, count >= 2 ? 3 : 2);
    if (count >= 2) z.repeat2(2 * count - 3);
    previous = q;
  }
}

/// OpenEXR's zip compression (chunks of 16 lines; each chunk's bytes split into the
/// even and the odd bytes, each byte less the one before it, plus 128, then a zlib
/// stream), encoded from what the ids are known to hold: runs. The id channels are
/// written as runs (output/zlib_stream.hpp), the range's bytes stored; no match is
/// searched for. A chunk no smaller so is written as it is, as OpenEXR does.
void encode_zip_runs(const IdRuns& ids, const DepthImage& range, Bytes& out) {
  constexpr int chunk_lines = 16;
  const int w = ids.width, h = ids.height;
  std::vector<std::uint32_t> values;  // (for chunks stored as they are)
  out.clear();
  put_header(out, w, h, 3);
  const std::size_t table = out.size();
  const int chunks = (h + chunk_lines - 1) / chunk_lines;
  out.resize(table + 8 * static_cast<std::size_t>(chunks));
  for (int c = 0; c < chunks; ++c) {
    const int y0 = c * chunk_lines, y1 = std::min(h, y0 + chunk_lines);
    const std::uint64_t offset = out.size();
    std::memcpy(out.data() + table + 8 * static_cast<std::size_t>(c), &offset, 8);
    put_i32(out, y0), put_i32(out, 0);
    const std::size_t start = out.size();
    const std::size_t raw = 12 * static_cast<std::size_t>(w) * static_cast<std::size_t>(y1 - y0);
    {
      ZlibWriter z(out);
      std::uint8_t previous = 128;  // the chunk's first byte is kept as it is
      for (int part = 0; part < 2; ++part) {
        for (int y = y0; y < y1; ++y) {
          const std::size_t n = 2 * static_cast<std::size_t>(w);
          if (n <= 65535) {  // one stored block, filled in place
            z.stored_in_place(n, [&](std::uint8_t* bytes) {
              predicted_half(range.row(y), w, part, previous, bytes);
            });
          } else {
            thread_local std::vector<std::uint8_t> half;
            half.resize(n);
            predicted_half(range.row(y), w, part, previous, half.data());
            z.stored(half.data(), n);
          }
          id_half(ids, y, &IdRuns::Run::category, part, previous, z);
          id_half(ids, y, &IdRuns::Run::object, part, previous, z);
        }
      }
      z.finish();
    }
    std::size_t size = out.size() - start;
    if (size >= raw) {
      out.resize(start);
      for (int y = y0; y < y1; ++y) put_lines(out, ids, range, y, values);
      size = raw;
    }
    const auto size32 = static_cast<std::int32_t>(size);
    std::memcpy(out.data() + start - 4, &size32, 4);
  }
}

}  // namespace

namespace {

/// The file through OpenEXR (every compression but none and runs).
void encode_with_openexr(const std::filesystem::path& file, const Image<std::uint32_t>& object,
                         const Image<std::uint32_t>& category, const DepthImage& range,
                         TruthCompression compression, Bytes& bytes) try {
  const int w = object.width, h = object.height;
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
  // No OpenEXR worker threads: frames are already written in parallel.
  Imf::OutputFile out(stream, header, 0);
  out.setFrameBuffer(frame);
  out.writePixels(h);
  // (the line offset table is written at the close)
} catch (const std::exception& e) {
  throw OutputError(file.string() + ": cannot encode the truth image: " + e.what());
}

/// Whether the file is built here, from the runs (none and runs, on a little-endian
/// machine: the layout is OpenEXR's, little-endian).
bool built_here(TruthCompression c) {
  return std::endian::native == std::endian::little &&
         (c == TruthCompression::none || c == TruthCompression::runs);
}

/// The file's bytes, built in memory: one buffer per thread (a frame's few MB are not
/// allocated, faulted in and freed again for every frame).
Bytes& frame_bytes() {
  thread_local Bytes bytes;
  return bytes;
}

}  // namespace

void write_truth_image(const std::filesystem::path& file, const IdRuns& ids,
                       const DepthImage& range, TruthCompression compression) {
  if (range.width != ids.width || range.height != ids.height ||
      ids.line.size() != static_cast<std::size_t>(ids.height) + 1)
    throw std::logic_error("write_truth_image: images of different sizes");
  Bytes& bytes = frame_bytes();
  if (!built_here(compression))
    encode_with_openexr(file, ids.object_image(), ids.category_image(), range, compression, bytes);
  else if (compression == TruthCompression::none)
    encode_uncompressed(ids, range, bytes);
  else
    encode_zip_runs(ids, range, bytes);
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

void write_truth_image(const std::filesystem::path& file, const Image<std::uint32_t>& object,
                       const Image<std::uint32_t>& category, const DepthImage& range,
                       TruthCompression compression) {
  const int w = object.width, h = object.height;
  if (category.width != w || category.height != h || range.width != w || range.height != h)
    throw std::logic_error("write_truth_image: images of different sizes");
  if (built_here(compression)) {
    write_truth_image(file, id_runs(object, category), range, compression);
    return;
  }
  Bytes& bytes = frame_bytes();
  encode_with_openexr(file, object, category, range, compression, bytes);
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
