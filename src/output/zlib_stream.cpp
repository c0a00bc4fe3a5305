#include "output/zlib_stream.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace aeoss {

namespace {

constexpr std::uint32_t adler_mod = 65521;
/// The most bytes whose sums fit 32 bits before a reduction (zlib's NMAX), a multiple of 16.
constexpr std::size_t adler_run = 5552;

struct Code {
  std::uint32_t bits;  ///< in stream order: the first bit in bit 0
  std::uint32_t count;
};

/// A Huffman code of `length` bits, its most significant bit first in the stream.
constexpr std::uint32_t reversed(std::uint32_t code, unsigned length) {
  std::uint32_t r = 0;
  for (unsigned i = 0; i < length; ++i) r |= ((code >> i) & 1u) << (length - 1 - i);
  return r;
}

/// Deflate's fixed literal/length code (RFC 1951 3.2.6).
constexpr Code fixed_code(unsigned symbol) {
  if (symbol < 144) return {reversed(0x30 + symbol, 8), 8};
  if (symbol < 256) return {reversed(0x190 + symbol - 144, 9), 9};
  if (symbol < 280) return {reversed(symbol - 256, 7), 7};
  return {reversed(0xC0 + symbol - 280, 8), 8};
}

constexpr std::array<Code, 256> literal_codes = [] {
  std::array<Code, 256> t{};
  for (unsigned s = 0; s < 256; ++s) t[s] = fixed_code(s);
  return t;
}();

/// For each match length 3–258 at distance 2: its length code, extra bits and the
/// distance code (1, five bits, no extra bits), as one run of bits.
constexpr std::array<Code, 259> match2_codes = [] {
  constexpr unsigned base[] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                               31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  constexpr unsigned extra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  std::array<Code, 259> t{};
  for (unsigned length = 3; length <= 258; ++length) {
    unsigned s = 28;
    while (base[s] > length) --s;
    const Code c = fixed_code(257 + s);
    const std::uint32_t distance = reversed(1, 5);
    t[length] = {c.bits | ((length - base[s]) << c.count) | (distance << (c.count + extra[s])),
                 c.count + extra[s] + 5};
  }
  return t;
}();

/// Adler-32's sums after `blocks` blocks of `width` bytes from (a, b), given the totals
/// over their lanes of the bytes (`sum`), of the sums before each block (`before`) and
/// of the bytes weighted width, width − 1, … 1 within their block (`weighted`).
void add_blocks(std::uint64_t& a, std::uint64_t& b, std::uint64_t width, std::size_t blocks,
                std::uint64_t sum, std::uint64_t before, std::uint64_t weighted) {
  b = (b + width * blocks * a + width * before + weighted) % adler_mod;
  a = (a + sum) % adler_mod;
}

}  // namespace

#if defined(__x86_64__)
namespace {
/// The sum of a register's eight 32-bit lanes.
__attribute__((target("avx2"))) std::uint64_t lanes_avx2(__m256i x) {
  alignas(32) std::uint32_t l[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(l), x);
  std::uint64_t t = 0;
  for (const std::uint32_t v : l) t += v;
  return t;
}

/// Adler-32's sums over the whole 32-byte blocks of `n` bytes at `p` (advanced past
/// them), with AVX2 (add_blocks, as the 16-byte blocks below).
__attribute__((target("avx2"))) void adler32_blocks_avx2(std::uint64_t& a, std::uint64_t& b,
                                                         const std::uint8_t*& p, std::size_t& n) {
  const __m256i zero = _mm256_setzero_si256(), ones = _mm256_set1_epi16(1);
  const __m256i weights =
      _mm256_setr_epi8(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14,
                       13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
  while (n >= 32) {
    const std::size_t blocks = std::min(n / 32, adler_run / 32);
    __m256i sum = zero, before = zero, weighted = zero;
    for (std::size_t k = 0; k < blocks; ++k, p += 32) {
      const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
      before = _mm256_add_epi32(before, sum);
      sum = _mm256_add_epi32(sum, _mm256_sad_epu8(v, zero));
      weighted =
          _mm256_add_epi32(weighted, _mm256_madd_epi16(_mm256_maddubs_epi16(v, weights), ones));
    }
    add_blocks(a, b, 32, blocks, lanes_avx2(sum), lanes_avx2(before), lanes_avx2(weighted));
    n -= blocks * 32;
  }
}
}  // namespace
#endif

namespace {
/// Adler-32's sums continued over n bytes without AVX2.
std::uint32_t adler32_sums(std::uint64_t a, std::uint64_t b, const std::uint8_t* p, std::size_t n) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i weights_lo = _mm_setr_epi16(16, 15, 14, 13, 12, 11, 10, 9);
  const __m128i weights_hi = _mm_setr_epi16(8, 7, 6, 5, 4, 3, 2, 1);
  while (n >= 16) {
    // Per 16 bytes v after a sum A: A += Σ v, B += 16 A + Σ (16 − i) v_i. Over K blocks,
    // B gains 16 K A₀ + 16 Σ_k (bytes before block k) + Σ the weighted sums.
    const std::size_t blocks = std::min(n / 16, adler_run / 16);
    __m128i sum = zero, before = zero, weighted = zero;
    for (std::size_t k = 0; k < blocks; ++k, p += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      before = _mm_add_epi32(before, sum);
      sum = _mm_add_epi32(sum, _mm_sad_epu8(v, zero));
      weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), weights_lo));
      weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), weights_hi));
    }
    auto lanes = [](__m128i x) {
      alignas(16) std::uint32_t l[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(l), x);
      return std::uint64_t{l[0]} + l[1] + l[2] + l[3];
    };
    add_blocks(a, b, 16, blocks, lanes(sum), lanes(before), lanes(weighted));
    n -= blocks * 16;
  }
#endif
  while (n > 0) {
    const std::size_t run = std::min(n, adler_run);
    for (std::size_t i = 0; i < run; ++i) {
      a += p[i];
      b += a;
    }
    a %= adler_mod;
    b %= adler_mod;
    p += run;
    n -= run;
  }
  return static_cast<std::uint32_t>(b << 16 | a);
}
}  // namespace

std::uint32_t adler32_update_portable(std::uint32_t adler, const std::uint8_t* p, std::size_t n) {
  return adler32_sums(adler & 0xffffu, adler >> 16, p, n);
}

std::uint32_t adler32_update(std::uint32_t adler, const std::uint8_t* p, std::size_t n) {
  std::uint64_t a = adler & 0xffffu, b = adler >> 16;
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) adler32_blocks_avx2(a, b, p, n);  // then what is left, under 32 bytes
#endif
  return adler32_sums(a, b, p, n);
}

ZlibWriter::ZlibWriter(Bytes& out) : out_(out) {
  // CMF 0x78: deflate with a 32 KiB window; FLG 0x01: no dictionary, the fastest
  // level, (CMF · 256 + FLG) a multiple of 31.
  out_.push_back(static_cast<char>(0x78));
  out_.push_back(static_cast<char>(0x01));
}

/// Codes gathered, then given to bits() up to 32 bits at a time.
class ZlibWriter::Codes {
 public:
  explicit Codes(ZlibWriter& z) : z_(z) {}
  void add(Code c) {
    if (count_ + c.count > 32) flush();
    codes_ |= std::uint64_t{c.bits} << count_;
    count_ += c.count;
  }
  void flush() {
    z_.bits(codes_, count_);
    codes_ = 0;
    count_ = 0;
  }

 private:
  ZlibWriter& z_;
  std::uint64_t codes_ = 0;
  unsigned count_ = 0;
};

void ZlibWriter::unstage() {
  const char* p = reinterpret_cast<const char*>(stage_);
  out_.insert(out_.end(), p, p + staged_);
  staged_ = 0;
}

void ZlibWriter::align() {
  unstage();
  for (; held_ > 0; held_ = held_ > 8 ? held_ - 8 : 0, acc_ >>= 8)
    out_.push_back(static_cast<char>(acc_ & 0xffu));
  acc_ = 0;
}

void ZlibWriter::open_fixed() {
  if (fixed_) return;
  bits(0b010, 3);  // not the last block; type 01, the fixed code
  fixed_ = true;
}

void ZlibWriter::close_fixed() {
  if (!fixed_) return;
  bits(0, 7);  // end of block: symbol 256, seven zero bits
  fixed_ = false;
}

void ZlibWriter::reduce() {
  a_ %= adler_mod;
  b_ %= adler_mod;
}

void ZlibWriter::sum(const std::uint8_t* bytes, std::size_t n) {
  reduce();
  const std::uint32_t s = adler32_update(static_cast<std::uint32_t>(b_ << 16 | a_), bytes, n);
  a_ = s & 0xffffu;
  b_ = s >> 16;
}

void ZlibWriter::sum_repeat(std::size_t n) {
  // n bytes q0, q1, q0, …: m pairs, then q0 once more if n is odd. Over the pairs,
  // A gains m (q0 + q1) and B gains 2m A + q0 m (m + 1) + q1 m² (the bytes' weights
  // 2m, 2m − 2, … for q0 and 2m − 1, 2m − 3, … for q1). m is reduced first: the sums
  // are polynomials in it.
  // With m under the modulus, a under 2^32 and the bytes under 256, B gains less than
  // 2^50 and A less than 2^25 (bound keeps them in range).
  const std::uint64_t q0 = last_[0], q1 = last_[1];
  const std::uint64_t m = n / 2 < adler_mod ? n / 2 : (n / 2) % adler_mod;
  b_ += 2 * m * a_ + q0 * (m * (m + 1)) + q1 * (m * m);
  a_ += m * (q0 + q1);
  if (n % 2 == 1) {
    a_ += q0;
    b_ += a_;
  }
  bound();
}

std::uint8_t* ZlibWriter::open_stored(std::size_t n) {
  close_fixed();
  bits(0b000, 3);  // not the last block; type 00, stored
  align();
  const auto len = static_cast<std::uint16_t>(n);
  const auto nlen = static_cast<std::uint16_t>(~len);
  const char header[4] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8),
                          static_cast<char>(nlen & 0xff), static_cast<char>(nlen >> 8)};
  out_.insert(out_.end(), header, header + 4);
  out_.resize(out_.size() + n);
  return reinterpret_cast<std::uint8_t*>(out_.data() + (out_.size() - n));
}

void ZlibWriter::close_stored(const std::uint8_t* p, std::size_t n) {
  sum(p, n);
  size_ += n;
  last_[0] = n >= 2 ? p[n - 2] : last_[1];
  last_[1] = p[n - 1];
}

void ZlibWriter::stored(const std::uint8_t* bytes, std::size_t n) {
  while (n > 0) {
    const std::size_t chunk = std::min<std::size_t>(n, 65535);
    std::memcpy(open_stored(chunk), bytes, chunk);
    close_stored(reinterpret_cast<const std::uint8_t*>(out_.data() + (out_.size() - chunk)), chunk);
    bytes += chunk;
    n -= chunk;
  }
}

void ZlibWriter::literals(const std::uint8_t* bytes, std::size_t n) {
  if (n == 0) return;
  open_fixed();
  Codes codes(*this);
  for (std::size_t i = 0; i < n; ++i) {
    codes.add(literal_codes[bytes[i]]);
    a_ += bytes[i];
    b_ += a_;
    bound();
  }
  codes.flush();
  last_[0] = n >= 2 ? bytes[n - 2] : last_[1];
  last_[1] = bytes[n - 1];
  size_ += n;
}

void ZlibWriter::repeat2(std::size_t n) {
  if (n < 3) {
    for (std::size_t i = 0; i < n; ++i) literal(last_[0]);
    return;
  }
  open_fixed();
  sum_repeat(n);
  size_ += n;
  if (n % 2 == 1) std::swap(last_[0], last_[1]);
  Codes codes(*this);  // (two matches of 258 bytes take 26 bits)
  while (n > 0) {
    std::size_t length = std::min<std::size_t>(n, 258);
    if (n - length > 0 && n - length < 3) length = n - 3;  // what is left is a match too
    codes.add(match2_codes[length]);
    n -= length;
  }
  codes.flush();
}

void ZlibWriter::finish() {
  close_fixed();
  bits(0b011, 3);  // the last block; type 01
  bits(0, 7);      // empty: its end at once
  align();
  reduce();
  const auto adler = static_cast<std::uint32_t>(b_ << 16 | a_);
  for (int shift = 24; shift >= 0; shift -= 8)
    out_.push_back(static_cast<char>((adler >> shift) & 0xffu));
}

}  // namespace aeoss
