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

TEST_CASE("illumination is computed again only when its conditions change", "[illuminate]") {
  Environment env;
  env.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Face f;
  f.vertices = {0, 1, 2};
  f.normal = {0, 0, 1};
  f.vertex_normals = {glm::normalize(dvec3(-1, 0, 1)), glm::normalize(dvec3(1, 0, 1)),
                      dvec3(0, 0, 1)};
  f.tones = {200, 100, 50, 40};
  env.faces.push_back(f);
  ToneCache cache(env);
  Conditions c;
  c.illumination = glm::normalize(dvec3(1, 0, 1));
  const auto first = cache.get(c, true);
  c.fog = {10.0, 500.0};  // fog is not illumination
  const auto second = cache.get(c, true);
  CHECK(first == second);
  CHECK(cache.computed() == 1);
  c.day_night = 0.5;
  const auto third = cache.get(c, true);
  CHECK(cache.computed() == 2);
  // Corner tones follow the vertex normals: the corner facing the light is brightest.
  REQUIRE(third->corner_first[0] == 0);
  CHECK(third->corner[1] > third->corner[2]);
  CHECK(third->corner[2] > third->corner[0]);
  CHECK(third->corner[1] == Approx(illuminated_tone(f.tones, f.vertex_normals[1], c)));
  CHECK(cache.get(c, false)->corner.empty());  // curvature off: flat tones only
}
