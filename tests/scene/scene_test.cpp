#include "scene/scene.hpp"

#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "../test_util.hpp"

using namespace aeoss;

namespace {

const char* ground = R"(
[scene]
name = "t"
origin = { lat = 30.0, lon = -86.0, height = 5.0 }
[terrain]
size = { east = 1000.0, north = 1000.0 }
tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }
)";

const char* box = R"(
[[object]]
model = "box_building"
name = "b"
at = { east = 10.0, north = -5.0 }
heading = 30.0
size = { length = 40.0, width = 20.0, height = 8.0 }
tones.roof  = { day_bright = 200, day_dark = 100, night_bright = 50, night_dark = 40 }
tones.walls = { day_bright = 150, day_dark = 90, night_bright = 160, night_dark = 150 }
)";

Environment compile_text(const std::string& text) {
  return compile_scene(read_toml_text(text, "s.toml"));
}

std::string error_of(const std::string& text) {
  try {
    compile_text(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a box building compiles to a closed solid with outward normals", "[scene]") {
  const Environment env = compile_text(std::string(ground) + box);
  REQUIRE(env.objects.size() == 2);
  const Object& b = env.objects[1];
  CHECK(b.face_count == 6);
  CHECK(b.layer == Layer::solid);
  // Closed: every edge is used once in each direction.
  std::map<std::pair<unsigned, unsigned>, int> edges;
  for (unsigned f = b.first_face; f < b.first_face + b.face_count; ++f) {
    const auto& v = env.faces[f].vertices;
    for (std::size_t i = 0; i < v.size(); ++i) ++edges[{v[i], v[(i + 1) % v.size()]}];
  }
  for (const auto& [e, count] : edges) {
    CHECK(count == 1);
    CHECK(edges.count({e.second, e.first}) == 1);
  }
  // Outward: each face's normal points away from the centroid.
  for (unsigned f = b.first_face; f < b.first_face + b.face_count; ++f)
    CHECK(glm::dot(env.faces[f].normal, b.centroid) - env.faces[f].offset < 0.0);
  // Bounds of a 40 x 20 box rotated 30 degrees about (10, -5).
  const double c = std::cos(30 * degrees), s = std::sin(30 * degrees);
  CHECK(b.bounds_max.x - b.bounds_min.x == Approx(40 * s + 20 * c));
  CHECK(b.bounds_max.y - b.bounds_min.y == Approx(40 * c + 20 * s));
  CHECK(b.bounds_max.z == Approx(8.0));
  CHECK(b.centroid.x == Approx(10.0));
  CHECK(b.centroid.y == Approx(-5.0));
  CHECK(b.centroid.z == Approx(4.0));
  // Roof tones on the face whose normal is up.
  for (unsigned f = b.first_face; f < b.first_face + b.face_count; ++f)
    if (env.faces[f].normal.z > 0.5) CHECK(env.faces[f].tones.day_bright == 200.0f);
}

TEST_CASE("the shipped missile complex compiles", "[scene]") {
  const Environment env = compile_scene(test::source_dir() / "terrain/missile-complex/scene.toml");
  CHECK(env.name == "missile-complex");
  int buildings = 0, pads = 0;
  for (const Object& o : env.objects) {
    buildings += o.layer == Layer::solid;
    pads += o.layer == Layer::decal;
  }
  CHECK(buildings + pads >= 12);
  CHECK(pads >= 3);
}

TEST_CASE("bad scenes fail with file:line:column, key and reason", "[scene][errors]") {
  CHECK(error_of(std::string(ground) + box + "\n[[object]]\nmodel = \"castle\"\nname = \"c\"\n") ==
        "s.toml:19:9: object[2].model: unknown model \"castle\"");
  std::string negative = std::string(ground) + box;
  negative.replace(negative.find("length = 40.0"), 13, "length = -4.0");
  CHECK(error_of(negative) ==
        "s.toml:14:19: object[1].size.length: value -4 is out of range: must be greater than 0");
  std::string unknown = std::string(ground) + box + "colour = 3\n";
  CHECK(error_of(unknown) == "s.toml:17:1: object[1].colour: unknown key");
  std::string lat = ground;
  lat.replace(lat.find("lat = 30.0"), 10, "lat = 95.0");
  CHECK(error_of(lat) ==
        "s.toml:4:18: scene.origin.lat: value 95 is out of range: must be between -90 and 90");
  std::string missing = ground;
  missing.replace(missing.find("name = \"t\"\n"), 11, "");
  CHECK(error_of(missing) == "s.toml:2:1: scene.name: required key is missing");
  CHECK(error_of(std::string(ground) + box + box)
            .find("object[2].name: object name \"b\" is already used") != std::string::npos);
}

TEST_CASE("every shipped scene compiles", "[scene]") {
  int scenes = 0;
  for (const auto& dir : std::filesystem::directory_iterator(test::source_dir() / "terrain")) {
    if (!std::filesystem::exists(dir.path() / "scene.toml")) continue;
    INFO(dir.path().string());
    const Environment env = compile_scene(dir.path() / "scene.toml");
    CHECK(env.name == dir.path().filename().string());
    CHECK(env.objects.size() >= 2);
    ++scenes;
  }
  CHECK(scenes >= 5);
}

namespace {

bool has_object(const Environment& env, const std::string& name) {
  for (const Object& o : env.objects)
    if (o.name == name) return true;
  return false;
}

const Object& object_named(const Environment& env, const std::string& name) {
  for (const Object& o : env.objects)
    if (o.name == name) return o;
  FAIL("no object " << name);
  return env.objects.front();
}

}  // namespace

TEST_CASE("the shipped scenes keep their names and show what they are for", "[scene][shipped]") {
  const auto terrain = test::source_dir() / "terrain";
  {
    const Environment env = compile_scene(terrain / "missile-complex/scene.toml");
    for (const char* name :
         {"launch-pad",       "service-tower",    "blockhouse",     "assembly-hall",
          "fuel-store-north", "fuel-store-south", "oxidizer-store", "control-center",
          "office-east",      "office-west",      "hangar",         "generator-house",
          "guard-house",      "water-tower-base", "apron-assembly", "apron-hangar",
          "road-south",       "road-east-west",   "helipad",        "missile",
          "scaffolding",      "entrance-sign"})
      CHECK(has_object(env, name));
    CHECK(!env.terrain.empty());
    CHECK(env.terrain.height_at(0.0, 0.0) ==
          0.0);  // the complex stands on level ground at the origin
    CHECK(object_named(env, "road-south").layer == Layer::decal);
    CHECK(env.unseparated.empty());
  }
  {
    const Environment env = compile_scene(terrain / "oil-storage/scene.toml");
    for (int k = 1; k <= 6; ++k) {
      const Object& tank = object_named(env, "tank-" + std::to_string(k));
      std::set<float> wall_tones;
      int curved = 0;
      for (std::uint32_t f = tank.first_face; f < tank.first_face + tank.face_count; ++f) {
        curved += !env.faces[f].vertex_normals.empty();
        if (!env.faces[f].vertex_normals.empty())
          wall_tones.insert(env.faces[f].tones.night_bright);
      }
      CHECK(curved == 48);            // 24 facets above and below the liquid line
      CHECK(wall_tones.size() == 2);  // the liquid line shows
    }
    CHECK(has_object(env, "berm-north"));
    CHECK(has_object(env, "pipe-main"));
  }
  {
    const Environment env = compile_scene(terrain / "aeoss-letters/scene.toml");
    for (const char* name : {"letter-A", "letter-E", "letter-O", "letter-S1", "letter-S2"}) {
      CHECK(has_object(env, name));
      CHECK(has_object(env, std::string(name) + "#2"));  // letters are built of convex parts
    }
  }
  {
    const Environment env = compile_scene(terrain / "house/scene.toml");
    const Object& house = object_named(env, "house");
    int roof = 0;
    for (std::uint32_t f = house.first_face; f < house.first_face + house.face_count; ++f) {
      const FourTones& t = env.faces[f].tones;
      if (env.faces[f].normal.z > 0.1) {
        ++roof;
        CHECK(t.day_bright > 200.0f);   // hot by day
        CHECK(t.night_bright < 50.0f);  // cold by night
      } else {
        CHECK(t.day_bright == t.night_bright);  // walls keep one temperature
        CHECK(t.day_dark == t.night_dark);
      }
    }
    CHECK(roof == 2);
  }
  {
    const Environment env = compile_scene(terrain / "city-block/scene.toml");
    CHECK(env.faces.size() >= 50000);
    CHECK(!env.terrain.empty());
    CHECK(env.unseparated.empty());
  }
}
