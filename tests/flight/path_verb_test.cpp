// `aeoss path` agrees with the manifest `aeoss render` writes, for every shipped
// flight path; `--kml` writes a track the importer reads back.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../test_util.hpp"
#include "app/path.hpp"
#include "app/render.hpp"
#include "core/error.hpp"
#include "flight/track.hpp"

using namespace aeoss;

namespace {

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("aeoss path is consistent with the frames' manifests", "[app][path]") {
  for (const char* name : {"missile-complex-fly-in", "oil-storage-orbit-dusk", "letters-pass",
                           "house-24h", "fog-roll-in", "oil-storage-survey-log"}) {
    INFO(name);
    const auto file = test::source_dir() / "flightpaths" / (std::string(name) + ".toml");
    const std::string frames = "1,2,60-240x45";
    RenderOptions r;
    r.flightpath = file;
    r.out = test::scratch_dir(std::string("path-") + name);
    r.frames = frames;
    r.quiet = true;
    const RenderSummary rendered = run_render(r);
    std::ifstream in(rendered.directory / "manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);

    PathOptions p;
    p.flightpath = file;
    p.frames = frames;
    p.json = true;
    const nlohmann::json json = nlohmann::json::parse(path_output(p).text);
    p.json = false;
    p.csv = true;
    const auto csv = parse_csv(path_output(p).text);

    REQUIRE(json["frames"].size() == manifest["frames"].size());
    REQUIRE(csv.size() == manifest["frames"].size() + 1);
    CHECK(json["frame_count"] == manifest["frame_count"]);
    CHECK(json["sequence"] == manifest["sequence"]);
    const auto& header = csv[0];
    auto column = [&](const std::string& key) {
      const auto it = std::find(header.begin(), header.end(), key);
      REQUIRE(it != header.end());
      return static_cast<std::size_t>(it - header.begin());
    };
    for (std::size_t i = 0; i < manifest["frames"].size(); ++i) {
      const nlohmann::json& m = manifest["frames"][i];
      const nlohmann::json& j = json["frames"][i];
      for (const char* part : {"camera", "conditions", "sensor"}) CHECK(j[part] == m[part]);
      CHECK(j["frame"] == m["frame"]);
      CHECK(j["time"] == m["time"]);
      CHECK(j["file"] == m["file"]);
      CHECK(j["seed"] == m["seed"]);
      const auto& row = csv[i + 1];
      CHECK(std::stoi(row[column("frame")]) == m["frame"].get<int>());
      for (const char* key : {"lat", "lon", "height", "east", "north", "up", "heading", "pitch",
                              "roll", "fov_horizontal", "fov_vertical"})
        CHECK(std::stod(row[column(key)]) == m["camera"][key].get<double>());
      CHECK(std::stod(row[column("time")]) == m["time"].get<double>());
      CHECK(std::stod(row[column("day_night")]) == m["conditions"]["day_night"].get<double>());
      CHECK(std::stod(row[column("light_up")]) == m["conditions"]["illumination"][2].get<double>());
      CHECK(std::stod(row[column("fog_half_distance")]) ==
            m["conditions"]["fog"]["half_distance"].get<double>());
      CHECK(std::stod(row[column("sky")]) == m["conditions"]["sky"].get<double>());
    }
  }
}

TEST_CASE("aeoss path --kml writes a track that reads back", "[app][path]") {
  const auto dir = test::scratch_dir("path-kml");
  PathOptions p;
  p.flightpath = test::source_dir() / "flightpaths/missile-complex-fly-in.toml";
  p.kml = dir / "fly-in.kml";
  run_path(p);
  const Track t = read_kml_track(*p.kml);
  REQUIRE(t.points.size() == 240);
  CHECK(t.points[0].position.lat == Approx(30.41587).margin(1e-9));
  CHECK(t.points[0].position.height == Approx(1520.0).margin(1e-4));
  CHECK(t.points[239].time == Approx(239.0 / 30.0).margin(1e-3));
}

TEST_CASE("aeoss path on a bad flight path writes nothing", "[app][path][errors]") {
  const auto dir = test::scratch_dir("path-bad");
  PathOptions p;
  p.flightpath = test::source_dir() / "tests/data/bad/waypoints-out-of-order.toml";
  p.kml = dir / "never.kml";
  CHECK_THROWS_AS(run_path(p), InputError);
  CHECK_FALSE(std::filesystem::exists(*p.kml));
  p.flightpath = test::source_dir() / "flightpaths/house-24h.toml";
  p.frames = "300";
  CHECK_THROWS_AS(run_path(p), InputError);
  CHECK_FALSE(std::filesystem::exists(*p.kml));
}
