// Positions along the flight path: geodesics (against GeographicLib's direct problem),
// ENU round trips, continuity at waypoints, and paths across the antimeridian and
// near a pole.
#include "flight/geodesic_path.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <catch2/catch.hpp>
#include <iostream>

#include "flight_test_util.hpp"

using namespace aeoss;

namespace {

const std::string look_down = "look_at = { lat = 0.0, lon = 0.0, height = -5000.0 }";

/// Largest frame-to-frame step (ECEF metres) and the largest speed implied by the
/// geodesic legs, for a path through `points` at one waypoint per `leg_seconds`.
struct Steps {
  double largest_step = 0.0;
  double fastest_leg = 0.0;
  double largest_change =
      0.0;  ///< |p[i+1] − 2 p[i] + p[i−1]|: how much one step differs from the next
};

}  // namespace

TEST_CASE("positions along a leg are GeographicLib's direct problem", "[flight][geodesic]") {
  const Geodetic a{30.0, -86.0, 1000.0}, b{31.5, -84.0, 400.0};
  const GeodesicPath path({0.0, 100.0}, {a, b}, -1.0);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double s12 = 0, azi1 = 0, azi2 = 0;
  geod.Inverse(a.lat, a.lon, b.lat, b.lon, s12, azi1, azi2);
  REQUIRE(path.leg_distance(0) == Approx(s12).epsilon(1e-12));
  double worst = 0.0;
  for (double t = 0.0; t <= 100.0; t += 2.5) {
    double lat = 0, lon = 0;
    geod.Direct(a.lat, a.lon, azi1, s12 * t / 100.0, lat, lon);
    const Geodetic g = path.at(t, {a.height, b.height});
    const double d = glm::length(to_ecef(g) - to_ecef({lat, lon, g.height}));
    worst = std::max(worst, d);
    CHECK(g.height == Approx(1000.0 - 6.0 * t));
  }
  std::cout << "figure: largest distance from GeographicLib Direct along a " << s12 / 1000.0
            << " km leg: " << worst * 1e3 << " mm\n";
  CHECK(worst < 1e-6);
}

TEST_CASE("frame positions round-trip through ENU to well under 1 mm", "[flight][geodesic]") {
  // A long, turning path about an origin it passes 100 km from.
  std::string text = test::header(2.0, 400.0, look_down);
  text += test::waypoint(0, 30.0, -87.0, 3000.0) + test::waypoint(100, 30.5, -86.2, 9000.0) +
          test::waypoint(250, 29.6, -85.5, 500.0) + test::waypoint(400, 30.9, -86.9, 12000.0);
  const FlightPath path = test::path_from("enu-round-trip", text);
  const Environment env = test::environment_at(30.4, -86.4, 20.0);
  const GeographicLib::LocalCartesian enu(env.origin.lat, env.origin.lon, env.origin.height);
  double worst = 0.0;
  for (const FrameSpec& s : frame_specs(path, env)) {
    double lat, lon, h;
    enu.Reverse(s.camera.position.x, s.camera.position.y, s.camera.position.z, lat, lon, h);
    worst = std::max(worst, glm::length(to_ecef({lat, lon, h}) - to_ecef(s.geodetic)));
  }
  std::cout << "figure: largest ENU round-trip error over " << path.frame_count
            << " frames up to 110 km from the origin: " << worst * 1e3 << " mm\n";
  CHECK(worst < 1e-3);
}

namespace {

dvec3 ecef_at(const GeodesicPath& p, const std::vector<double>& heights, double t) {
  return to_ecef(p.at(t, heights));
}

}  // namespace

TEST_CASE("position and velocity are continuous at waypoints and blend edges",
          "[flight][geodesic]") {
  // Sharp turns and changes of speed and climb: the legs' own velocities differ by
  // tens of metres per second at every waypoint.
  const std::vector<Geodetic> pts{{30.0, -86.0, 0},
                                  {30.02, -86.0, 0},
                                  {30.02, -85.97, 0},
                                  {30.0, -85.99, 0},
                                  {30.05, -86.05, 0}};
  const std::vector<double> times{0, 20, 30, 60, 75};
  const std::vector<double> heights{500, 900, 800, 300, 1500};
  const GeodesicPath path(times, pts, 4.0);
  // The velocity jump as seen by one-sided difference quotients with step h: for a C1
  // path it is O(h) (acceleration times h) and shrinks tenfold with h; a real jump stays.
  auto velocity_jump = [&](double t, double h) {
    const dvec3 p = ecef_at(path, heights, t);
    const dvec3 before = (p - ecef_at(path, heights, t - h)) / h;
    const dvec3 after = (ecef_at(path, heights, t + h) - p) / h;
    return glm::length(after - before);
  };
  const double h = 1e-4;
  double worst_position = 0.0, worst_velocity = 0.0, worst_fine = 0.0, largest_leg_jump = 0.0;
  for (std::size_t i = 1; i + 1 < times.size(); ++i) {
    const double tau = path.blend_half_width(i);
    REQUIRE(tau == Approx(4.0));
    for (double t : {times[i] - tau, times[i], times[i] + tau}) {
      worst_velocity = std::max(worst_velocity, velocity_jump(t, h));
      worst_fine = std::max(worst_fine, velocity_jump(t, h / 10));
      worst_position = std::max(worst_position, glm::length(ecef_at(path, heights, t + 1e-9) -
                                                            ecef_at(path, heights, t - 1e-9)));
    }
    // The path passes through the waypoint at its time.
    const Geodetic at = path.at(times[i], heights);
    CHECK(glm::length(to_ecef(at) - to_ecef({pts[i].lat, pts[i].lon, heights[i]})) < 1e-6);
    // What an unblended path would do: the legs' velocities at the waypoint.
    const GeodesicPath sharp(times, pts, 0.0);
    const dvec3 p = ecef_at(sharp, heights, times[i]);
    largest_leg_jump =
        std::max(largest_leg_jump, glm::length((ecef_at(sharp, heights, times[i] + h) - p) / h -
                                               (p - ecef_at(sharp, heights, times[i] - h)) / h));
  }
  std::cout << "figure: at waypoints and blend edges, largest position jump "
            << worst_position * 1e3 << " mm (t ± 1 ns), velocity jump by difference quotients "
            << worst_velocity << " m/s (h = " << h << " s), " << worst_fine
            << " m/s (h = " << h / 10 << " s); without blending the velocity jumps by up to "
            << largest_leg_jump << " m/s\n";
  CHECK(worst_fine < 0.2 * worst_velocity);  // shrinks with h: no jump
  CHECK(largest_leg_jump > 50.0);            // the check below would catch an unblended corner
  CHECK(worst_position < 1e-5);
  CHECK(worst_velocity < 0.05);
}

namespace {

/// Frame-to-frame steps of a flight path's frames in ECEF, against the fastest leg.
Steps steps_of(const FlightPath& path, const Environment& env) {
  Steps s;
  const auto specs = frame_specs(path, env);
  for (std::size_t i = 1; i < specs.size(); ++i) {
    const dvec3 p = to_ecef(specs[i].geodetic), q = to_ecef(specs[i - 1].geodetic);
    s.largest_step = std::max(s.largest_step, glm::length(p - q));
    if (i + 1 < specs.size())
      s.largest_change =
          std::max(s.largest_change, glm::length(to_ecef(specs[i + 1].geodetic) - 2.0 * p + q));
  }
  for (std::size_t k = 0; k + 1 < path.waypoints.size(); ++k)
    s.fastest_leg =
        std::max(s.fastest_leg, path.route.leg_distance(k) /
                                    (path.waypoints[k + 1].time - path.waypoints[k].time));
  return s;
}

}  // namespace

TEST_CASE("a path across the antimeridian has no jumps", "[flight][geodesic]") {
  std::string text = test::header(10.0, 60.0, look_down);
  text += test::waypoint(0, -16.8, 179.6, 2000) + test::waypoint(20, -17.0, 179.95, 2000) +
          test::waypoint(40, -17.1, -179.7, 2500) + test::waypoint(60, -16.9, -179.4, 2500);
  const FlightPath path = test::path_from("antimeridian", text);
  const Environment env = test::environment_at(-17.0, 180.0, 0.0);
  const Steps s = steps_of(path, env);
  const double dt = 0.1;
  std::cout << "figure: antimeridian: largest frame-to-frame step " << s.largest_step
            << " m (fastest leg " << s.fastest_leg * dt
            << " m per frame), largest change from one step to the next " << s.largest_change
            << " m\n";
  // A jump would be a step far beyond the legs' speed, or one step unlike the next.
  CHECK(s.largest_step <= s.fastest_leg * dt * 1.5);
  CHECK(s.largest_change <= 0.05 * s.fastest_leg * dt);
  CHECK(s.largest_step > 0.0);
  // ENU positions are continuous across the meridian too, and within the legs' extent.
  const auto specs = frame_specs(path, env);
  for (std::size_t i = 1; i < specs.size(); ++i)
    CHECK(glm::length(specs[i].camera.position - specs[i - 1].camera.position) <=
          s.fastest_leg * dt * 1.5);
  CHECK(specs.front().geodetic.lon > 179.0);
  CHECK(specs.back().geodetic.lon < -179.0);
}

TEST_CASE("a path over the pole has no jumps", "[flight][geodesic]") {
  std::string text = test::header(10.0, 60.0, look_down);
  // Over the North Pole: longitude swings through 180° within a few frames.
  text += test::waypoint(0, 89.95, 0.0, 1000) + test::waypoint(20, 89.98, 90.0, 1000) +
          test::waypoint(40, 89.97, -150.0, 1200) + test::waypoint(60, 89.9, -120.0, 1200);
  const FlightPath path = test::path_from("pole", text);
  const Environment env = test::environment_at(90.0, 0.0, 0.0);
  const Steps s = steps_of(path, env);
  std::cout << "figure: near the pole: largest frame-to-frame step " << s.largest_step
            << " m (fastest leg " << s.fastest_leg * 0.1
            << " m per frame), largest change from one step to the next " << s.largest_change
            << " m\n";
  CHECK(s.largest_step <= s.fastest_leg * 0.1 * 1.5);
  CHECK(s.largest_change <= 0.05 * s.fastest_leg * 0.1);
  CHECK(s.largest_step > 0.0);
}

TEST_CASE("waypoints given a ground speed take the leg's geodesic length at that speed",
          "[flight]") {
  std::string text = test::header(1.0, 100.0, look_down);
  text += test::waypoint(0, 30.0, -86.0, 500) +
          "\n[[waypoint]]\nspeed = 50.0\nlat = 30.01\nlon = -86.0\nheight = 500\n";
  const FlightPath path = test::path_from("speed", text);
  REQUIRE(path.waypoints.size() == 2);
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(30.0, -86.0, 30.01, -86.0, s12);
  CHECK(path.waypoints[1].time == Approx(s12 / 50.0).epsilon(1e-12));
}

TEST_CASE("heights above terrain resolve against the scene's height grid", "[flight]") {
  std::string text = test::header(1.0, 10.0, look_down);
  text += "\n[[waypoint]]\ntime = 0\nlat = 30.0\nlon = -86.0\nheight_above_terrain = 100\n";
  text += "\n[[waypoint]]\ntime = 10\nlat = 30.0\nlon = -85.99\nheight_above_terrain = 100\n";
  const FlightPath path = test::path_from("agl", text);
  Environment env = test::environment_at(30.0, -86.0, 20.0);
  // A ramp rising 0.05 m per metre east.
  env.terrain = {-500.0, -500.0, 100.0, 21, 11, {}};
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 21; ++c) env.terrain.heights.push_back(0.05 * (-500.0 + 100.0 * c));
  const FrameSpec first = frame_spec(path, env, 1), last = frame_spec(path, env, 11);
  const double east = last.camera.position.x;
  CHECK(first.camera.position.z == Approx(100.0).margin(1e-3));
  // 100 m above the terrain's height at the last waypoint (the up axis tilts 0.008°
  // over a kilometre, hence the small margin).
  CHECK(last.camera.position.z == Approx(100.0 + env.terrain.height_at(east, 0.0)).margin(0.2));
  CHECK(path_warnings(path, env).empty());
}
