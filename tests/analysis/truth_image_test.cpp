// The truth EXR: what is written decodes to exactly the images in memory, bit for bit,
// for every compression, read back by OpenEXR itself and by read_truth_image.
#include "output/truth_image.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompressionAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "../test_util.hpp"

using namespace aeoss;

namespace {

std::uint32_t bits(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("the truth EXR decodes to exactly the ids and ranges written", "[truth]") {
  // 37 or 61 × 23: neither a multiple of zip's 16 lines nor of a word, and lines that
  // leave the range's byte split 5 values after its 16-value steps, or 8 + 5; ids up to
  // 2^32 − 1; ranges with infinity, zero, a denormal and neighbouring floats.
  const int w = GENERATE(37, 61), h = 23;
  TruthImage t{Image<std::uint32_t>(w, h), Image<std::uint32_t>(w, h), DepthImage(w, h)};
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < t.object.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const std::size_t run = i / 5;  // runs, as in a frame, and noise between them
    t.object.pixels[i] = run % 3 == 0 ? 0u
                                      : (run % 7 == 1 ? 0xFFFFFFFFu - state % 4
                                                      : static_cast<std::uint32_t>(run % 11));
    t.category.pixels[i] = run % 3 == 0 ? 0u : 70000u + static_cast<std::uint32_t>(i % 3);
    const float r = 100.0f + static_cast<float>(i) * 0.37f + static_cast<float>(state % 1000);
    t.range.pixels[i] = t.object.pixels[i] == 0u ? std::numeric_limits<float>::infinity() : r;
  }
  t.range.pixels[1] = 0.0f;
  t.range.pixels[2] = std::numeric_limits<float>::denorm_min();
  t.range.pixels[3] = std::nextafter(1000.0f, 2000.0f);
  const auto dir = test::scratch_dir("truth-image");
  const std::pair<TruthCompression, Imf::Compression> all[] = {
      {TruthCompression::none, Imf::NO_COMPRESSION},
      {TruthCompression::rle, Imf::RLE_COMPRESSION},
      {TruthCompression::zips, Imf::ZIPS_COMPRESSION},
      {TruthCompression::zip, Imf::ZIP_COMPRESSION},
      {TruthCompression::piz, Imf::PIZ_COMPRESSION},
      {TruthCompression::runs, Imf::ZIP_COMPRESSION}};
  for (const auto& [compression, exr] : all) {
    const auto file = (dir / std::to_string(static_cast<int>(exr))).replace_extension(".exr");
    write_truth_image(file, t, compression);
    // OpenEXR's own reader: the channels, their types, the compression, the pixels.
    Imf::InputFile in(file.c_str());
    REQUIRE(in.header().compression() == exr);
    const Imf::ChannelList& channels = in.header().channels();
    REQUIRE(channels.findChannel("object") != nullptr);
    REQUIRE(channels.findChannel("class") != nullptr);
    REQUIRE(channels.findChannel("Z") != nullptr);
    CHECK(channels.findChannel("object")->type == Imf::UINT);
    CHECK(channels.findChannel("class")->type == Imf::UINT);
    CHECK(channels.findChannel("Z")->type == Imf::FLOAT);
    const Imath::Box2i window = in.header().dataWindow();
    REQUIRE(window.min.x == 0);
    REQUIRE(window.min.y == 0);
    REQUIRE(window.max.x == w - 1);
    REQUIRE(window.max.y == h - 1);
    std::vector<std::uint32_t> object(t.object.size()), category(t.object.size());
    std::vector<float> range(t.object.size());
    Imf::FrameBuffer frame;
    const std::size_t row = sizeof(std::uint32_t) * static_cast<std::size_t>(w);
    frame.insert("object", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(object.data()), 4, row));
    frame.insert("class", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(category.data()), 4, row));
    frame.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(range.data()), 4, row));
    in.setFrameBuffer(frame);
    in.readPixels(0, h - 1);
    const TruthImage back = read_truth_image(file);
    for (std::size_t i = 0; i < t.object.size(); ++i) {
      REQUIRE(object[i] == t.object.pixels[i]);
      REQUIRE(category[i] == t.category.pixels[i]);
      REQUIRE(bits(range[i]) == bits(t.range.pixels[i]));
      REQUIRE(back.object.pixels[i] == t.object.pixels[i]);
      REQUIRE(back.category.pixels[i] == t.category.pixels[i]);
      REQUIRE(bits(back.range.pixels[i]) == bits(t.range.pixels[i]));
    }
    // Equal images, equal bytes (no time stamp).
    const auto again = dir / "again.exr";
    write_truth_image(again, t, compression);
    CHECK(bytes_of(again) == bytes_of(file));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the truth EXR without compression is the file OpenEXR writes, byte for byte",
          "[truth]") {
  // The uncompressed file is built without OpenEXR; OpenEXR's own writer, given the same
  // channels, gives the expected bytes. Sizes: one element, odd ones, a frame's.
  const auto dir = test::scratch_dir("truth-image-bytes");
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{37, 23}, std::pair{5, 300}, std::pair{640, 480}}) {
    TruthImage t{Image<std::uint32_t>(w, h), Image<std::uint32_t>(w, h), DepthImage(w, h)};
    for (std::size_t i = 0; i < t.object.size(); ++i) {
      t.object.pixels[i] = static_cast<std::uint32_t>(i * 2654435761u);
      t.category.pixels[i] = static_cast<std::uint32_t>(i % 7);
      t.range.pixels[i] = 0.25f * static_cast<float>(i) + 1.0f;
    }
    const auto ours = dir / "ours.exr", theirs = dir / "theirs.exr";
    write_truth_image(ours, t, TruthCompression::none);
    {
      Imf::Header header(w, h);
      header.compression() = Imf::NO_COMPRESSION;
      header.channels().insert("object", Imf::Channel(Imf::UINT));
      header.channels().insert("class", Imf::Channel(Imf::UINT));
      header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
      const std::size_t row = 4 * static_cast<std::size_t>(w);
      Imf::FrameBuffer frame;
      frame.insert("object",
                   Imf::Slice(Imf::UINT, reinterpret_cast<char*>(t.object.pixels.data()), 4, row));
      frame.insert("class", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(t.category.pixels.data()),
                                       4, row));
      frame.insert("Z",
                   Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(t.range.pixels.data()), 4, row));
      Imf::OutputFile out(theirs.c_str(), header, 0);
      out.setFrameBuffer(frame);
      out.writePixels(h);
    }
    INFO(w << " x " << h);
    const std::string a = bytes_of(ours), b = bytes_of(theirs);
    REQUIRE(a.size() == b.size());
    CHECK(a == b);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "the runs compression keeps a frame's ids in their runs, and stores a chunk that "
    "would not shrink as it is",
    "[truth]") {
  const auto dir = test::scratch_dir("truth-image-runs");
  const int w = 640, h = 480;
  auto check = [&](const TruthImage& t, const std::string& name) {
    const auto file = dir / (name + ".exr");
    write_truth_image(file, t, TruthCompression::runs);
    Imf::InputFile in(file.c_str());
    REQUIRE(in.header().compression() == Imf::ZIP_COMPRESSION);
    const TruthImage back = read_truth_image(file);
    for (std::size_t i = 0; i < t.object.size(); ++i) {
      INFO(name << ": element " << i);
      REQUIRE(back.object.pixels[i] == t.object.pixels[i]);
      REQUIRE(back.category.pixels[i] == t.category.pixels[i]);
      REQUIRE(bits(back.range.pixels[i]) == bits(t.range.pixels[i]));
    }
    return std::filesystem::file_size(file);
  };
  // A frame's layout: sky above a horizon, ground below, boxes of objects on it; ids
  // small and large (a run's two half-bytes differ), runs of one element too.
  TruthImage frame{Image<std::uint32_t>(w, h), Image<std::uint32_t>(w, h), DepthImage(w, h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
      std::uint32_t id = y < 150 ? 0u : 1u;
      if (y >= 200 && y < 300 && x >= 100 && x < 260) id = 7;
      if (y >= 220 && y < 400 && x >= 300 && x < 310) id = 0x00012345u;
      if (y >= 250 && y < 260 && x % 3 == 0) id = 0xFFFFFFFEu - static_cast<std::uint32_t>(x);
      frame.object.pixels[i] = id;
      frame.category.pixels[i] = id == 0 ? 0u : (id == 1 ? 1u : 2u + id % 5);
      frame.range.pixels[i] =
          id == 0 ? std::numeric_limits<float>::infinity()
                  : 50.0f + 0.731f * static_cast<float>(x) + 1.37f * static_cast<float>(h - y);
    }
  // The range is stored (4 bytes an element); the ids cost a few bytes a run: measured
  // 73 783 bytes over the range's (1 302 583 in all), against 2 457 600 for the ids as
  // they are. The bound allows 20 % more.
  const std::uintmax_t range_bytes = 4u * static_cast<std::uintmax_t>(w) * h;
  const std::uintmax_t size = check(frame, "frame");
  CHECK(size > range_bytes);
  CHECK(size < range_bytes + 88000);
  // Every element its own id: no chunk shrinks, so each is stored as it is and the file
  // is the uncompressed one less the 450 line offsets and chunk heads zip's 30 replace.
  TruthImage noise{Image<std::uint32_t>(w, h), Image<std::uint32_t>(w, h), DepthImage(w, h)};
  std::uint32_t state = 99;
  for (std::size_t i = 0; i < noise.object.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    noise.object.pixels[i] = state;
    noise.category.pixels[i] = state >> 7;
    noise.range.pixels[i] = static_cast<float>(state % 100000) * 0.01f;
  }
  const std::uintmax_t stored = check(noise, "noise");
  write_truth_image(dir / "none.exr", noise, TruthCompression::none);
  CHECK(stored == std::filesystem::file_size(dir / "none.exr") - 450 * (8 + 8));
  std::filesystem::remove_all(dir);
}
