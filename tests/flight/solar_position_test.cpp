// The solar position against Meeus's worked examples and the geometry of local noon.
#include "flight/solar_position.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace aeoss;

TEST_CASE("dates parse to UTC seconds and print back", "[flight][sun]") {
  double s = 0;
  std::string problem;
  REQUIRE(parse_utc_seconds("1970-01-01T00:00:00Z", s, problem));
  CHECK(s == 0.0);
  REQUIRE(parse_utc_seconds("2000-01-01T12:00:00Z", s, problem));
  CHECK(s == 946728000.0);  // J2000.0 in Unix time
  REQUIRE(parse_utc_seconds("2026-06-21T00:00:00-05:00", s, problem));
  CHECK(utc_text(s) == "2026-06-21T05:00:00Z");
  REQUIRE(parse_utc_seconds("2024-02-29T23:59:30.5+01:30", s, problem));
  CHECK(utc_text(s) == "2024-02-29T22:29:30.500Z");
  CHECK_FALSE(parse_utc_seconds("2026-06-21 00:00:00Z", s, problem));
  CHECK_FALSE(parse_utc_seconds("2026-06-21T00:00:00", s, problem));
  CHECK(problem == "expected 'Z' or a UTC offset such as '-05:00' after the time");
  CHECK_FALSE(parse_utc_seconds("2026-13-01T00:00Z", s, problem));
}

TEST_CASE("declination and equation of time match Meeus's examples 25.a and 28.b",
          "[flight][sun]") {
  double s = 0;
  std::string problem;
  REQUIRE(parse_utc_seconds("1992-10-13T00:00:00Z", s, problem));
  const SolarPosition p = solar_position(s, 0.0, 0.0);
  CHECK(p.declination == Approx(-(7.0 + 47.0 / 60 + 6.0 / 3600)).margin(0.002));  // −7°47′06″
  CHECK(p.equation_of_time == Approx(13.0 + 42.7 / 60).margin(0.02));             // 13m42.7s
}

TEST_CASE("at local apparent noon the sun stands due south at 90° − latitude + declination",
          "[flight][sun]") {
  double midnight = 0;
  std::string problem;
  REQUIRE(parse_utc_seconds("2026-06-21T00:00:00Z", midnight, problem));
  for (const double lat : {30.48, 51.48, -33.9}) {
    const double lon = -86.5;
    const SolarPosition at_midnight = solar_position(midnight, lat, lon);
    // Apparent noon: 12:00 local mean time minus the equation of time.
    const double noon = midnight + (12.0 * 60 - 4.0 * lon - at_midnight.equation_of_time) * 60.0;
    const SolarPosition p = solar_position(noon, lat, lon);
    CHECK(p.elevation == Approx(90.0 - std::abs(lat - p.declination)).margin(0.01));
    const double expected = lat > p.declination ? 180.0 : 0.0;  // south, or north of the sun
    const double off = std::fmod(std::abs(p.azimuth - expected), 360.0);
    CHECK(std::min(off, 360.0 - off) < 0.5);
    CHECK(p.declination == Approx(23.44).margin(0.01));  // the June solstice
    // An hour later the sun has moved west and sunk.
    const SolarPosition later = solar_position(noon + 3600.0, lat, lon);
    CHECK(later.elevation < p.elevation);
  }
  // Half a day on, at the antimeridian of noon, the sun is below the horizon at 30° N.
  CHECK(solar_position(midnight + 6 * 3600.0, 30.48, -86.5).elevation < -10.0);
}
