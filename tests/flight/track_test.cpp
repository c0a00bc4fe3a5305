// CSV and KML imports: a known path written out and read back, and bad files.
#include "flight/track.hpp"

#include <catch2/catch.hpp>
#include <iostream>

#include "flight/geodesic_path.hpp"
#include "flight_test_util.hpp"

using namespace aeoss;

namespace {

const std::string known_path = [] {
  std::string text = test::header(5.0, 40.0, "", "start = \"2026-03-01T10:00:00Z\"\n");
  text += test::waypoint(0, 30.40, -86.60, 1500) + test::waypoint(15, 30.43, -86.57, 900) +
          test::waypoint(40, 30.45, -86.52, 300);
  text += "\n[[attitude]]\ntime = 0\nheading = 30\npitch = -15\n";
  text += "\n[[attitude]]\ntime = 40\nheading = 80\npitch = -5\nroll = 10\n";
  return text;
}();

std::string csv_of(const std::vector<FrameSpec>& specs) {
  std::string out = "# a flight log\nTime, Lat, Lon, Height, Heading, Pitch, Roll, Speed\n";
  char line[256];
  for (const FrameSpec& s : specs) {
    std::snprintf(line, sizeof line, "%.6f,%.10f,%.10f,%.4f,%.8f,%.8f,%.8f,0\n",
                  1000.0 + s.flight_time, s.geodetic.lat, s.geodetic.lon, s.geodetic.height,
                  s.attitude.heading, s.attitude.pitch, s.attitude.roll);
    out += line;
  }
  return out;
}

/// Reads the known path, writes its frames as a track, flies the track, and returns
/// the largest position (metres) and boresight (degrees) differences frame by frame.
std::pair<double, double> round_trip(const std::string& file, const std::string& contents) {
  const FlightPath original = test::path_from("track-known", known_path);
  const Environment env = test::environment_at(30.45, -86.55, 10.0);
  const auto specs = frame_specs(original, env);
  test::write_file("track-import", file, contents.empty() ? csv_of(specs) : contents);
  std::string text = test::header(5.0, 40.0, "");
  text += "\n[track]\nfile = \"" + file + "\"\n";
  const FlightPath imported = test::path_from("track-import", text);
  REQUIRE(imported.waypoints.size() == specs.size());
  const auto again = frame_specs(imported, env);
  double position = 0.0, angle = 0.0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    position = std::max(position, glm::length(again[i].camera.position - specs[i].camera.position));
    // The chord between unit vectors: the angle in radians, without acos's loss near 1.
    angle =
        std::max(angle, glm::length(again[i].camera.axes[0] - specs[i].camera.axes[0]) / degrees);
  }
  return {position, angle};
}

}  // namespace

TEST_CASE("a CSV flight log reproduces the path it was written from", "[flight][import]") {
  const auto [position, angle] = round_trip("log.csv", "");
  std::cout << "figure: CSV import: largest position difference " << position * 1e3
            << " mm, boresight " << angle << "°\n";
  CHECK(position < 1e-3);
  CHECK(angle < 1e-6);
}

TEST_CASE("a KML gx:Track reproduces the path it was written from", "[flight][import]") {
  const FlightPath original = test::path_from("track-known", known_path);
  const Environment env = test::environment_at(30.45, -86.55, 10.0);
  std::vector<TrackPoint> points;
  for (const FrameSpec& s : frame_specs(original, env))
    points.push_back({s.flight_time, s.geodetic, s.attitude, {}});
  const std::string kml = track_kml("known", points, original.start_utc);
  const auto [position, angle] = round_trip("track.kml", kml);
  std::cout << "figure: KML import: largest position difference " << position * 1e3
            << " mm, boresight " << angle << "°\n";
  CHECK(position < 1e-3);
  CHECK(angle < 1e-5);
  const Track t = read_kml_track(test::folder_of("track-import") / "track.kml");
  CHECK(t.has_start);
  CHECK(t.start_utc == original.start_utc);
  CHECK_FALSE(t.above_terrain);  // absolute
}

TEST_CASE("KML altitude modes choose the height reference", "[flight][import]") {
  auto read = [](const std::string& mode) {
    const std::string text =
        "<kml><Document><Placemark><gx:Track>" + mode +
        "\n<when>2026-01-01T00:00:00Z</when>\n<when>2026-01-01T00:00:10Z</when>\n"
        "<gx:coord>-86.5 30.4 120</gx:coord>\n<gx:coord>-86.49 30.41 130</gx:coord>\n"
        "</gx:Track></Placemark></Document></kml>\n";
    return read_kml_track(test::write_file("kml-modes", "t.kml", text));
  };
  const Track absolute = read("<altitudeMode>absolute</altitudeMode>");
  CHECK_FALSE(absolute.above_terrain);
  CHECK(absolute.points[1].position.height == 130.0);
  CHECK(absolute.points[1].time == 10.0);
  const Track relative = read("<gx:altitudeMode>relativeToGround</gx:altitudeMode>");
  CHECK(relative.above_terrain);
  CHECK(relative.points[0].position.height == 120.0);
  const Track clamped = read("");
  CHECK(clamped.above_terrain);
  CHECK(clamped.points[0].position.height == 0.0);
}

namespace {

std::string csv_error(const std::string& text) {
  const auto file = test::write_file("csv-errors", "bad.csv", text);
  try {
    read_csv_track(file);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.substr(what.find("bad.csv"));
  }
  return "";
}

}  // namespace

TEST_CASE("bad CSV logs fail with file:line:column", "[flight][import][errors]") {
  CHECK(csv_error("time,lat,lon\n0,30,-86\n") ==
        "bad.csv:1:1: height: missing column (needed: time, lat, lon, height; optional: heading, "
        "pitch, roll)");
  CHECK(csv_error("time,lat,lon,height,heading\n0,30,-86,100,5\n") ==
        "bad.csv:1:1: pitch: missing column: heading, pitch and roll come together");
  CHECK(csv_error("time,lat,lon,height\n0,30,-86,100\n1, 30.1,x86,100\n") ==
        "bad.csv:3:9: lon: \"x86\" is not a number");
  CHECK(csv_error("time,lat,lon,height\n0,30,-86,100\n1,30.1,-86\n") ==
        "bad.csv:3:11: 3 fields, the header names 4");
  CHECK(csv_error("time,lat,lon,height\n0,95,-86,100\n") ==
        "bad.csv:2:3: lat: value 95 is out of range: must be between -90 and 90");
  CHECK(csv_error("time,lat,lon,height\n5,30,-86,100\n5,30,-86,100\n") ==
        "bad.csv:3:1: time: two samples at the same time");
  CHECK(csv_error("time,lat,lon,height\n5,30,-86,100\n4,30,-86,100\n") ==
        "bad.csv:3:1: time: times out of order: must increase from one sample to the next");
  CHECK(csv_error("time,lat,lon,height\n") == "bad.csv:1:1: the track has no samples");
}

TEST_CASE("bad KML tracks fail with file:line:column", "[flight][import][errors]") {
  auto error = [](const std::string& body) {
    const auto file = test::write_file("kml-errors", "bad.kml",
                                       "<kml>\n<gx:Track>\n" + body + "</gx:Track>\n</kml>\n");
    try {
      read_kml_track(file);
    } catch (const InputError& e) {
      const std::string what = e.what();
      return what.substr(what.find("bad.kml"));
    }
    return std::string();
  };
  CHECK(error("<when>2026-01-01T00:00:00Z</when>\n<gx:coord>-86.5 abc 10</gx:coord>\n") ==
        "bad.kml:4:17: gx:coord: not a number");
  CHECK(error("<when>2026-01-01</when>\n<gx:coord>-86.5 30 10</gx:coord>\n") ==
        "bad.kml:3:7: when: expected an ISO 8601 date and time such as \"2026-06-21T06:00:00Z\"");
  CHECK(error("<when>2026-01-01T00:00:00Z</when>\n") ==
        "bad.kml:2:1: gx:Track: 1 <when> but 0 <gx:coord> elements");
}
