#include "app/crosscheck.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "output/image_codec.hpp"

using namespace aeoss;

namespace {

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// A CSV row without its two time columns (scan_ms, embree_ms: the 5th and 6th).
std::string without_times(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(row);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (i != 4 && i != 5) out += cells[i] + ",";
  return out;
}

CrosscheckOptions tiny_options(const std::string& scratch) {
  CrosscheckOptions o;
  o.flightpath = test::source_dir() / "tests/cases/tiny/fly-in.toml";
  o.out = test::scratch_dir(scratch);
  o.quiet = true;
  return o;
}

}  // namespace

TEST_CASE("crosscheck writes a CSV row per frame and a JSON summary", "[app][crosscheck]") {
  CrosscheckOptions o = tiny_options("crosscheck-csv");
  o.diff_images = true;
  const CrosscheckSummary s = run_crosscheck(o);
  REQUIRE(s.frames.size() == 6);
  const auto csv = lines_of(text_of(s.directory / "crosscheck.csv"));
  REQUIRE(csv.size() == 7);
  CHECK(csv[0] ==
        "frame,agreement,edge_disagreement,interior_disagreement,scan_ms,embree_ms,"
        "scan_line_wrong,ray_casting_wrong,coplanar,pairs");
  CHECK(csv[1].rfind("1,", 0) == 0);
  CHECK(csv[6].rfind("6,", 0) == 0);
  std::ifstream in(s.directory / "crosscheck.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["sequence"] == "fly-in");
  CHECK(j["frames_checked"] == 6);
  REQUIRE(j["frames"].size() == 6);
  CHECK(j["lowest_agreement"].get<double>() == Approx(s.lowest_agreement));
  CHECK(j["totals"]["interior_disagreement"] == s.total.interior_disagreement);
  CHECK(j["passed"] == true);
  for (const FrameCheck& f : s.frames) {
    CHECK(f.comparison.agreement >= 0.99);
    CHECK(f.comparison.interior_disagreement == 0);
    CHECK(f.embree_ms > 0.0);
  }
  std::string why;
  auto png = codec::image_codec().open((s.directory / "crosscheck_0001.png").string(), why);
  REQUIRE(png);
  CHECK(png->width() == 160);
  CHECK(png->channels().size() == 3);
}

TEST_CASE("crosscheck reports are the same for any thread count and frame split",
          "[app][crosscheck][determinism]") {
  CrosscheckOptions a = tiny_options("crosscheck-det-1");
  a.threads = 1;
  CrosscheckOptions b = tiny_options("crosscheck-det-2");
  b.threads = 2;
  CrosscheckOptions odd = tiny_options("crosscheck-det-odd");
  odd.frames = "1-6x2";
  const auto ra = lines_of(text_of(run_crosscheck(a).directory / "crosscheck.csv"));
  const auto rb = lines_of(text_of(run_crosscheck(b).directory / "crosscheck.csv"));
  const auto ro = lines_of(text_of(run_crosscheck(odd).directory / "crosscheck.csv"));
  REQUIRE(ra.size() == rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) CHECK(without_times(ra[i]) == without_times(rb[i]));
  REQUIRE(ro.size() == 4);
  for (std::size_t k = 1; k < ro.size(); ++k)
    CHECK(without_times(ro[k]) == without_times(ra[2 * k - 1]));
}

TEST_CASE("crosscheck under its --fail-below threshold fails after writing the reports",
          "[app][crosscheck]") {
  CrosscheckOptions o;
  // Rays through the shared edges of the case's roofs disagree at the edge elements.
  o.flightpath = test::source_dir() / "tests/cases/shared-edges/flight.toml";
  o.out = test::scratch_dir("crosscheck-fail");
  o.quiet = true;
  o.fail_below = 0.9999;
  CHECK_THROWS_AS(run_crosscheck(o), CrosscheckFailed);
  CHECK(std::filesystem::exists(o.out / "shared-edges" / "crosscheck.csv"));
  std::ifstream in(o.out / "shared-edges" / "crosscheck.json");
  CHECK(nlohmann::json::parse(in)["passed"] == false);
  o.fail_below = 0.99;
  CHECK(run_crosscheck(o).below.empty());
}

TEST_CASE("crosscheck with a bad frame selection writes nothing", "[app][crosscheck][errors]") {
  CrosscheckOptions o = tiny_options("crosscheck-bad");
  o.out /= "never";
  o.frames = "9-12";
  CHECK_THROWS_AS(run_crosscheck(o), InputError);
  CHECK_FALSE(std::filesystem::exists(o.out));
}

TEST_CASE("the shipped flight paths agree to 99.9 % with no interior disagreement",
          "[app][crosscheck][shipped]") {
  // Every third frame of every shipped flight path (the whole sequences are checked by
  // `aeoss crosscheck flightpaths/<name>.toml --fail-below 0.999`).
  int paths = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::source_dir() / "flightpaths")) {
    if (entry.path().extension() != ".toml") continue;
    ++paths;
    CrosscheckOptions o;
    o.flightpath = entry.path();
    o.out = test::scratch_dir("crosscheck-shipped");
    o.frames = "1-" + std::to_string(read_flight_path(entry.path()).frame_count) + "x3";
    o.quiet = true;
    const CrosscheckSummary s = run_crosscheck(o);
    INFO(entry.path().filename().string() << ": lowest agreement " << s.lowest_agreement);
    CHECK(s.lowest_agreement >= 0.999);
    CHECK(s.total.interior_disagreement == 0);
  }
  CHECK(paths >= 1);
}

TEST_CASE("crosscheck --flicker measures the sub-element scaffolding",
          "[app][crosscheck][flicker]") {
  CrosscheckOptions o;
  o.flightpath = test::source_dir() / "tests/cases/subpixel-scaffolding/flight.toml";
  o.out = test::scratch_dir("crosscheck-flicker");
  o.frames = "1-10";
  o.quiet = true;
  o.flicker = 4;
  o.flicker_reference = 4;
  CHECK_THROWS_AS(run_crosscheck(o), InputError);
  CHECK_FALSE(std::filesystem::exists(o.out / "subpixel-scaffolding"));
  o.flicker_reference = 8;
  const CrosscheckSummary s = run_crosscheck(o);
  REQUIRE(s.ray_flicker);
  CHECK(s.ray_flicker->frame_pairs == 9);
  // Point-sampled scan lines and one ray per element sample the same element centres;
  // anti-aliased scan lines (area coverage) and 4×4 rays (a sample every quarter
  // element, the poles' width) flicker far less.
  REQUIRE(s.scan_line_point_flicker);
  CHECK(s.scan_line_point_flicker->flicker == Approx(s.ray_flicker->flicker).margin(1e-3));
  CHECK(s.scan_line_flicker->flicker < 0.5 * s.ray_flicker->flicker);
  CHECK(s.ray_flicker->blinks > 0);
  CHECK(s.supersampled_flicker->flicker < 0.5 * s.ray_flicker->flicker);
  std::ifstream in(s.directory / "crosscheck.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["flicker"]["ray"]["blinks"] == s.ray_flicker->blinks);
  CHECK(j["flicker"]["supersample"] == 4);
}
