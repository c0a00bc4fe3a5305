
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "../test_util.hpp"
#include "app/render.hpp"
#include "core/error.hpp"
#include "output/image_codec.hpp"

using namespace aeoss;

TEST_CASE("render writes numbered, non-constant frames, a manifest and a cross-check",
          "[app][e2e]") {
  const auto out = test::scratch_dir("e2e");
  RenderOptions o;
  o.flightpath = test::source_dir() / "tests/cases/tiny/fly-in.toml";
  o.out = out;
  o.crosscheck = true;
  o.quiet = true;
  const RenderSummary summary = run_render(o);
  CHECK(summary.directory == out / "fly-in");
  REQUIRE(summary.files.size() == 6);
  for (int f = 1; f <= 6; ++f) {
    const auto file = summary.directory / ("frame_000" + std::to_string(f) + ".png");
    REQUIRE(std::filesystem::exists(file));
    std::string why;
    auto in = codec::image_codec().open(file.string(), why);
    REQUIRE(in);
    CHECK(in->width() == 160);
    CHECK(in->height() == 120);
    std::vector<std::uint8_t> px(160 * 120);
    REQUIRE(in->read(0, 1, codec::Sample::uint8, px.data(), why));
    const std::set<std::uint8_t> values(px.begin(), px.end());
    CHECK(values.size() > 20);
  }
  for (double a : summary.agreement) CHECK(a >= 0.99);

  std::ifstream in(summary.directory / "manifest.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  CHECK(m["sequence"] == "fly-in");
  REQUIRE(m["frames"].size() == 6);
  CHECK(m["frames"][0]["file"] == "frame_0001.png");
  CHECK(m["frames"][5]["time"].get<double>() == Approx(5.0 / 3.0));
  CHECK(m["frames"][0]["camera"]["lat"].get<double>() == Approx(30.4660));
  CHECK(m["frames"][0]["seed"] == 1);
  CHECK(m["frames"][0]["crosscheck"]["agreement"].get<double>() >= 0.99);
}

TEST_CASE("frames are byte-identical for any thread count and any split", "[app][determinism]") {
  auto render = [](const std::string& name, int threads, const std::string& frames) {
    RenderOptions o;
    o.flightpath = test::source_dir() / "tests/cases/tiny/fly-in.toml";
    o.out = test::scratch_dir(name);
    o.threads = threads;
    o.frames = frames;
    o.quiet = true;
    return run_render(o).directory;
  };
  const auto one = render("det-1", 1, "all");
  const auto two = render("det-2", 2, "all");
  const auto part_a = render("det-a", 2, "1-6x2");
  const auto part_b = render("det-b", 1, "2,4,6");
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  for (int f = 1; f <= 6; ++f) {
    const std::string name = "frame_000" + std::to_string(f) + ".png";
    const std::string reference = bytes(one / name);
    CHECK(bytes(two / name) == reference);
    CHECK(bytes((f % 2 ? part_a : part_b) / name) == reference);
  }
}

TEST_CASE("a bad flight path writes nothing", "[app][errors]") {
  const auto out = test::scratch_dir("bad") / "never";
  RenderOptions o;
  o.flightpath = test::source_dir() / "tests/data/bad/waypoints-out-of-order.toml";
  o.out = out;
  o.quiet = true;
  CHECK_THROWS_AS(run_render(o), InputError);
  CHECK_FALSE(std::filesystem::exists(out));
}
