#include "illuminate/illuminate.hpp"

#include <catch2/catch.hpp>

using namespace aeoss;

TEST_CASE("the four tones mix by illumination angle and day/night factor", "[illuminate]") {
  const FourTones t{200.0f, 100.0f, 40.0f, 20.0f};
  Conditions c;
  c.illumination = {0.0, 0.0, 1.0};
  const dvec3 up(0, 0, 1), down(0, 0, -1), side(1, 0, 0);

  c.day_night = 1.0;
  CHECK(illuminated_tone(t, up, c) == Approx(200.0));    // lit straight on: day-bright
  CHECK(illuminated_tone(t, down, c) == Approx(100.0));  // lit from behind: day-dark
  CHECK(illuminated_tone(t, side, c) == Approx(150.0));  // cosine 0: halfway
  c.day_night = 0.0;
  CHECK(illuminated_tone(t, up, c) == Approx(40.0));
  CHECK(illuminated_tone(t, down, c) == Approx(20.0));
  c.day_night = 0.5;
  CHECK(illuminated_tone(t, up, c) == Approx(120.0));
  CHECK(illuminated_tone(t, down, c) == Approx(60.0));
  c.day_night = 1.0;
  c.illumination_strength = 0.0;  // no light: dark tones everywhere
  CHECK(illuminated_tone(t, up, c) == Approx(100.0));
}

TEST_CASE("a house's roof and walls reverse order of brightness from day to night",
          "[illuminate]") {
  // The seed's uninsulated house: roof hot by day, cold by night; walls constant.
  const FourTones roof{230, 200, 30, 30}, walls{90, 90, 160, 160};
  Conditions c;
  c.illumination = glm::normalize(dvec3(0.3, -0.5, 0.8));
  const dvec3 roof_n(0, 0, 1), wall_n(0, -1, 0);
  c.day_night = 1.0;
  CHECK(illuminated_tone(roof, roof_n, c) > illuminated_tone(walls, wall_n, c));
  c.day_night = 0.0;
  CHECK(illuminated_tone(roof, roof_n, c) < illuminated_tone(walls, wall_n, c));
}
