#pragma once
/// A zlib stream (RFC 1950 around RFC 1951's deflate) built from pieces the caller
/// chooses, with no search for matches: bytes stored as they are, bytes under deflate's
/// fixed Huffman code, and repeats of the last two bytes (a match at distance 2). It is
/// for data whose runs the caller already knows, such as the truth EXR's id channels
/// (output/truth_image.cpp): their cost is per run, not per byte. Any inflater reads
/// the result.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/image.hpp"

namespace aeoss {

class ZlibWriter {
 public:
  using Bytes = std::vector<char, DefaultInitAllocator<char>>;
  /// Appends to `out` (what it holds already is kept): the zlib header now, the rest as
  /// it is written.
  explicit ZlibWriter(Bytes& out);
  /// `n` bytes in stored blocks.
  void stored(const std::uint8_t* bytes, std::size_t n);
  /// `n` (1 to 65 535) bytes in one stored block, which `fill(p)` writes at p in place:
  /// no copy of them is made.
  template <class Fill>
  void stored_in_place(std::size_t n, Fill fill) {
    if (n == 0 || n > 65535)
      throw std::logic_error("ZlibWriter::stored_in_place: 1 to 65535 bytes");
    std::uint8_t* p = open_stored(n);
    fill(p);
    close_stored(p, n);
  }
  /// One byte under the fixed Huffman code.
  void literal(std::uint8_t byte) { literals(&byte, 1); }
  /// `n` bytes under the fixed Huffman code.
  void literals(const std::uint8_t* bytes, std::size_t n);
  /// `n` more bytes continuing the last two written: b[−2], b[−1], b[−2], … Needs two
  /// bytes written before; fewer than 3 are written as literals.
  void repeat2(std::size_t n);
  /// The last block and the Adler-32 checksum. Nothing may be written after.
  void finish();
  /// The uncompressed bytes written so far.
  std::size_t size() const { return size_; }

 private:
  /// A stored block's header, and room for its n bytes at the end of the output.
  std::uint8_t* open_stored(std::size_t n);
  /// The checksum and the last bytes of the n bytes at p, now written.
  void close_stored(const std::uint8_t* p, std::size_t n);
  /// `count` (up to 32) more bits of the stream, the first in bit 0 of `value`.
  void bits(std::uint64_t value, unsigned count) {
    // Onto fewer than 32 held: four bytes leave at once.
    acc_ |= value << held_;
    held_ += count;
    if (held_ < 32) return;
    std::uint8_t* b = stage_ + staged_;
    b[0] = static_cast<std::uint8_t>(acc_ & 0xffu);
    b[1] = static_cast<std::uint8_t>((acc_ >> 8) & 0xffu);
    b[2] = static_cast<std::uint8_t>((acc_ >> 16) & 0xffu);
    b[3] = static_cast<std::uint8_t>((acc_ >> 24) & 0xffu);
    acc_ >>= 32;
    held_ -= 32;
    staged_ += 4;
    if (staged_ == sizeof stage_) unstage();
  }
  /// The staged bytes appended to the output.
  void unstage();
  class Codes;
  void align();
  void open_fixed();
  void close_fixed();
  /// Adler-32 of bytes, and of a repeat of the last two bytes.
  void sum(const std::uint8_t* bytes, std::size_t n);
  void sum_repeat(std::size_t n);
  /// Adler-32's sums reduced (a_ and b_ under the modulus).
  void reduce();
  /// Reduced when they could outgrow what sum_repeat and literals add safely.
  void bound() {
    if (a_ >= std::uint64_t{1} << 32 || b_ >= std::uint64_t{1} << 61) reduce();
  }

  Bytes& out_;
  std::uint64_t acc_ = 0;  ///< bits not yet appended, the first in bit 0
  unsigned held_ = 0;      ///< how many
  /// Whole bytes of bits, gathered here before they are appended to the output in one go.
  std::uint8_t stage_[256];
  unsigned staged_ = 0;
  bool fixed_ = false;  ///< in a fixed-code block
  /// Adler-32's sums, reduced modulo 65 521 only when they grow large (bound) and
  /// before they are used.
  std::uint64_t a_ = 1, b_ = 0;
  std::uint8_t last_[2] = {0, 0};  ///< the last two bytes, the latest in [1]
  std::size_t size_ = 0;
};

/// The Adler-32 checksum (RFC 1950) of `n` bytes, continuing `adler` (1 to start).
std::uint32_t adler32_update(std::uint32_t adler, const std::uint8_t* bytes, std::size_t n);
/// The same without AVX2 (SSE2 and plain C++), as on machines that lack it: for the tests.
std::uint32_t adler32_update_portable(std::uint32_t adler, const std::uint8_t* bytes,
                                      std::size_t n);

}  // namespace aeoss
