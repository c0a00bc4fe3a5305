#include "flight/flight_path.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <catch2/catch.hpp>
#include <fstream>

#include "../test_util.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

const std::filesystem::path tiny = test::source_dir() / "tests/cases/tiny";

/// Writes the tiny fly-in with one substitution into a scratch file beside a copy of
/// its scene, and returns the error reading it gives ("" if none).
std::string error_with(const std::string& from, const std::string& to) {
  const auto dir = test::scratch_dir("flight-errors");
  std::filesystem::copy_file(tiny / "scene.toml", dir / "scene.toml");
  std::ifstream in(tiny / "fly-in.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(dir / "f.toml") << text;
  try {
    const FlightPath path = read_flight_path(dir / "f.toml");
    const Environment env = compile_scene(path.scene);
    frame_specs(path, env);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.substr(what.find("f.toml"));
  }
  return "";
}

}  // namespace

TEST_CASE("waypoint positions match GeographicLib's ENU about the scene origin", "[flight]") {
  const FlightPath path = read_flight_path(tiny / "fly-in.toml");
  const Environment env = compile_scene(path.scene);
  REQUIRE(path.frame_count == 6);
  const FrameSpec first = frame_spec(path, env, 1);
  // Independent route: geodetic -> ECEF -> rotate into the origin's ENU by hand.
  const auto& earth = GeographicLib::Geocentric::WGS84();
  double X, Y, Z, X0, Y0, Z0;
  earth.Forward(30.4660, -86.5300, 300.0, X, Y, Z);
  earth.Forward(env.origin.lat, env.origin.lon, env.origin.height, X0, Y0, Z0);
  const double la = env.origin.lat * degrees, lo = env.origin.lon * degrees;
  const dvec3 d(X - X0, Y - Y0, Z - Z0);
  const dvec3 east(-std::sin(lo), std::cos(lo), 0);
  const dvec3 north(-std::sin(la) * std::cos(lo), -std::sin(la) * std::sin(lo), std::cos(la));
  const dvec3 up(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
  CHECK(first.camera.position.x == Approx(glm::dot(d, east)).margin(1e-6));
  CHECK(first.camera.position.y == Approx(glm::dot(d, north)).margin(1e-6));
  CHECK(first.camera.position.z == Approx(glm::dot(d, up)).margin(1e-6));
  CHECK(first.geodetic.lat == 30.4660);
}

TEST_CASE("frames interpolate linearly between waypoints and condition keys", "[flight]") {
  const FlightPath path = read_flight_path(tiny / "fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const FrameSpec mid = frame_spec(path, env, 4);  // t = 1.0 s of 2.0
  CHECK(mid.time == Approx(1.0));
  CHECK(mid.geodetic.lat == Approx(30.4670));
  CHECK(mid.geodetic.height == Approx(225.0));
  CHECK(mid.conditions.day_night == Approx(0.5));
  CHECK(mid.conditions.fog.half_distance == Approx(11000.0));
  // The boresight is a unit vector toward the look-at point; axes are orthonormal.
  const dmat3& a = mid.camera.axes;
  CHECK(glm::dot(a[0], a[1]) == Approx(0.0).margin(1e-12));
  CHECK(glm::dot(a[0], a[2]) == Approx(0.0).margin(1e-12));
  CHECK(glm::length(a[1]) == Approx(1.0));
  CHECK(a[2].z > 0.0);  // w points up
  CHECK(mid.attitude.pitch < 0.0);
}

TEST_CASE("bad flight paths fail with file:line:column, key and reason", "[flight][errors]") {
  CHECK(error_with("lat = 30.4660", "lat = 95.0") ==
        "f.toml:17:7: waypoint[1].lat: value 95 is out of range: must be between -90 and 90");
  CHECK(error_with("time = 2.0\nlat", "time = 0.0\nlat") ==
        "f.toml:21:1: waypoint[2].time: two keys at the same time");
  CHECK(error_with("time = 0.0\nlat", "time = 3.0\nlat") ==
        "f.toml:21:1: waypoint[2].time: times out of order: must increase from one key to the next");
  CHECK(error_with("preset = \"flir\"", "preset = \"radar\"") ==
        "f.toml:13:10: sensor.preset: unknown sensor preset \"radar\" (known: visual, flir, llltv)");
  CHECK(error_with("fps = 3\n", "fps = 3\nfsp = 3\n") == "f.toml:5:1: sequence.fsp: unknown key");
  CHECK(error_with("duration = 2.0\n", "") == "f.toml:2:1: sequence.duration: required key is missing");
  CHECK(error_with("look_at = { lat = 30.4700, lon = -86.5300, height = 25.0 }",
                   "look_at = { lat = 30.4660, lon = -86.5300, height = 300.0 }") ==
        "f.toml:10:11: camera.look_at: the look-at point is at the camera's position at frame 1");
}
