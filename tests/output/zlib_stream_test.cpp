// The zlib stream writer against zlib itself: its Adler-32 against zlib's, and every
// stream it writes (stored, literal and repeated pieces in any order) inflated by
// zlib's uncompress to exactly the bytes meant.
#include "output/zlib_stream.hpp"

#include <zlib.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <vector>

using namespace aeoss;

namespace {

std::vector<std::uint8_t> random_bytes(std::mt19937& rng, std::size_t n) {
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng() & 0xffu);
  return b;
}

/// zlib's inflate of the whole stream: its bytes, or an empty vector with `ok` false.
std::vector<std::uint8_t> inflate(const ZlibWriter::Bytes& z, std::size_t expected, bool& ok) {
  std::vector<std::uint8_t> out(expected + 1);
  uLongf size = static_cast<uLongf>(out.size());
  ok = uncompress(out.data(), &size, reinterpret_cast<const Bytef*>(z.data()),
                  static_cast<uLong>(z.size())) == Z_OK;
  out.resize(ok ? size : 0);
  return out;
}

}  // namespace

TEST_CASE("adler32_update is zlib's Adler-32 for every length, alignment and start", "[zlib]") {
  std::mt19937 rng(7);
  const std::vector<std::uint8_t> data = random_bytes(rng, (1u << 20) + 64);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 300; ++n) lengths.push_back(n);
  for (std::size_t n : {5551u, 5552u, 5553u, 11104u, 65543u, 1u << 20}) lengths.push_back(n);
  for (const std::size_t n : lengths)
    for (const std::size_t offset : {0u, 1u, 7u, 15u})
      for (const std::uint32_t s : {1u, 65520u << 16 | 54321u}) {  // halves below 65521
        INFO(n << " bytes at " << offset << " from " << s);
        const uLong expected = adler32(s, data.data() + offset, static_cast<uInt>(n));
        REQUIRE(adler32_update(s, data.data() + offset, n) == expected);
        REQUIRE(adler32_update_portable(s, data.data() + offset, n) == expected);  // no AVX2
      }
  // All 0xff: the largest sums before a reduction.
  const std::vector<std::uint8_t> ones(200000, 0xff);
  const uLong expected = adler32(1, ones.data(), static_cast<uInt>(ones.size()));
  REQUIRE(adler32_update(1, ones.data(), ones.size()) == expected);
  REQUIRE(adler32_update_portable(1, ones.data(), ones.size()) == expected);
}

TEST_CASE("a zlib stream of stored, literal and repeated pieces inflates to those bytes",
          "[zlib]") {
  std::mt19937 rng(2026);
  const std::size_t repeats[] = {0,   1,   2,   3,   4,   5,   257, 258,
                                 259, 260, 261, 262, 515, 516, 517, 1277};
  for (int trial = 0; trial < 200; ++trial) {
    ZlibWriter::Bytes z;
    ZlibWriter w(z);
    std::vector<std::uint8_t> expected;
    const int pieces = 1 + static_cast<int>(rng() % 40);
    for (int p = 0; p < pieces; ++p) {
      const auto kind = static_cast<unsigned>(expected.size() < 2 ? rng() % 2 : rng() % 3);
      if (kind == 0) {
        const std::size_t sizes[] = {1, 2, 3, 100, 1280, 65535, 65536, 70001};
        const std::size_t n = sizes[rng() % (trial < 20 ? 8 : 5)];
        const std::vector<std::uint8_t> b = random_bytes(rng, n);
        if (n <= 65535 && rng() % 2)  // the same bytes written in place
          w.stored_in_place(n, [&](std::uint8_t* at) { std::copy(b.begin(), b.end(), at); });
        else
          w.stored(b.data(), b.size());
        expected.insert(expected.end(), b.begin(), b.end());
      } else if (kind == 1) {
        // One literal, or a few at once (their codes gathered before they are written).
        const std::vector<std::uint8_t> b = random_bytes(rng, rng() % 2 ? 1 : 1 + rng() % 40);
        if (b.size() == 1)
          w.literal(b[0]);
        else
          w.literals(b.data(), b.size());
        expected.insert(expected.end(), b.begin(), b.end());
      } else {
        const std::size_t n = rng() % 2 ? repeats[rng() % std::size(repeats)] : rng() % 3000;
        w.repeat2(n);
        for (std::size_t i = 0; i < n; ++i) expected.push_back(expected[expected.size() - 2]);
      }
    }
    REQUIRE(w.size() == expected.size());
    w.finish();
    bool ok = false;
    const std::vector<std::uint8_t> back = inflate(z, expected.size(), ok);
    INFO("trial " << trial << ", " << pieces << " pieces, " << expected.size() << " bytes");
    REQUIRE(ok);  // a wrong checksum fails here too
    REQUIRE(back == expected);
  }
}

TEST_CASE("a repeat costs bits per 258 bytes, not per byte", "[zlib]") {
  ZlibWriter::Bytes z;
  ZlibWriter w(z);
  w.literal(17);
  w.literal(200);
  w.repeat2(1'000'000);
  w.finish();
  // 3 876 matches of 258 bytes at 18 bits each: 8.7 kB.
  CHECK(z.size() < 9000);
  bool ok = false;
  const std::vector<std::uint8_t> back = inflate(z, 1'000'002, ok);
  REQUIRE(ok);
  REQUIRE(back.size() == 1'000'002);
  for (std::size_t i = 0; i < back.size(); ++i) REQUIRE(back[i] == (i % 2 == 0 ? 17 : 200));
}

TEST_CASE("the checksum holds over repeats whose sums outgrow 64 bits unless reduced", "[zlib]") {
  // Each repeat of 2 · 65 520 bytes (m = 65 520, the most below the modulus) adds about
  // 2^25 to A and 2^17 · A to B: without reductions in between, B passes 2^64 within the
  // 3 000 repeats. Then a stored block, whose sum starts from the reduced sums.
  constexpr std::size_t n = 2 * 65520;
  const std::vector<std::uint8_t> pattern = [] {
    std::vector<std::uint8_t> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = i % 2 == 0 ? 0xff : 0xfe;
    return p;
  }();
  const std::uint8_t tail[] = {1, 2, 3, 250};
  ZlibWriter::Bytes z;
  ZlibWriter w(z);
  w.literals(pattern.data(), 2);
  uLong expected = adler32(1, pattern.data(), 2);
  for (int k = 0; k < 3000; ++k) {
    w.repeat2(n);
    expected = adler32(expected, pattern.data(), static_cast<uInt>(n));
  }
  w.stored(tail, sizeof tail);
  expected = adler32(expected, tail, sizeof tail);
  w.finish();
  REQUIRE(z.size() >= 4);
  const auto* end = reinterpret_cast<const unsigned char*>(z.data() + z.size());
  const uLong written = uLong{end[-4]} << 24 | uLong{end[-3]} << 16 | uLong{end[-2]} << 8 | end[-1];
  CHECK(written == expected);
}
