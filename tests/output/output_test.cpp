#include "output/output.hpp"

#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>

#include "../test_util.hpp"
#include "output/rgb_image.hpp"

using namespace aeoss;

TEST_CASE("frame names are 1-based, zero-padded and match their pattern", "[output]") {
  CHECK(frame_file_name(1, 240) == "frame_0001.png");
  CHECK(frame_file_name(240, 240) == "frame_0240.png");
  CHECK(frame_file_name(7, 123456) == "frame_000007.png");
  CHECK(frame_file_pattern(240) == "frame_%04d.png");
  CHECK(frame_file_pattern(123456) == "frame_%06d.png");
}

TEST_CASE("a PNG frame reads back with its values and leaves no temporary file", "[output]") {
  const auto dir = test::scratch_dir("output-png");
  DisplayImage d{Image<std::uint16_t>(5, 3), 8};
  for (std::size_t i = 0; i < d.levels.size(); ++i)
    d.levels.pixels[i] = static_cast<std::uint16_t>(i * 17);
  write_png8(dir / "frame_0001.png", d);
  auto in = OIIO::ImageInput::open((dir / "frame_0001.png").string());
  REQUIRE(in);
  CHECK(in->spec().width == 5);
  CHECK(in->spec().height == 3);
  CHECK(in->spec().nchannels == 1);
  std::vector<std::uint8_t> px(15);
  REQUIRE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, px.data()));
  for (std::size_t i = 0; i < px.size(); ++i) CHECK(px[i] == i * 17);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  CHECK(files == 1);
}

TEST_CASE("a frame that cannot be written is an output error", "[output][errors]") {
  DisplayImage d{Image<std::uint16_t>(2, 2), 8};
  CHECK_THROWS_AS(write_png8("/nonexistent-dir/frame_0001.png", d), OutputError);
}

TEST_CASE("an RGB PNG reads back with its values", "[output]") {
  const auto dir = test::scratch_dir("output-rgb");
  std::vector<std::uint8_t> rgb(4 * 2 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 10);
  write_png_rgb8(dir / "diff.png", 4, 2, rgb);
  auto in = OIIO::ImageInput::open((dir / "diff.png").string());
  REQUIRE(in);
  CHECK(in->spec().width == 4);
  CHECK(in->spec().height == 2);
  CHECK(in->spec().nchannels == 3);
  std::vector<std::uint8_t> px(rgb.size());
  REQUIRE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  CHECK(px == rgb);
  CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 1);
  CHECK_THROWS_AS(write_png_rgb8(dir / "bad.png", 4, 3, rgb), std::invalid_argument);
  CHECK_THROWS_AS(write_png_rgb8(dir / "no-such-folder" / "x.png", 4, 2, rgb), OutputError);
}

TEST_CASE("frame numbers are read back from frame file names", "[output]") {
  CHECK(frame_number_of("frame_0042.png") == 42);
  CHECK(frame_number_of("frame_123456.exr") == 123456);
  CHECK(frame_number_of("frame_0007.tif") == 7);
  CHECK(frame_number_of("frame_0007.exr", ".exr") == 7);
  CHECK_FALSE(frame_number_of("frame_0007.png", ".exr"));
  CHECK_FALSE(frame_number_of(".frame_0001.12-0.tmp.png"));
  CHECK_FALSE(frame_number_of("frame_.png"));
  CHECK_FALSE(frame_number_of("frame_12a.png"));
  CHECK_FALSE(frame_number_of("manifest.json"));
}
