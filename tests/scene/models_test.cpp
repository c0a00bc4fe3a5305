// Each page of the model book: face count, closedness, outward normals, bounds against
// its parameters, and the curvature normals of the curved models.
#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>

#include "../test_util.hpp"
#include "scene/model_book.hpp"
#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

Environment one(const std::string& object) {
  return compile_text(std::string(flat_ground) +
                      "[[object]]\nname = \"m\"\nat = { east = 0.0, north = 0.0 }\n" + object);
}

void check_solid(const Environment& env, const std::vector<std::uint32_t>& parts) {
  REQUIRE(!parts.empty());
  for (std::uint32_t o : parts) {
    INFO("part " << env.objects[o].name);
    CHECK(closed(env, o));
    CHECK(convex_outward(env, o));
    CHECK(env.objects[o].layer == Layer::solid);
  }
}

}  // namespace

TEST_CASE("every model book page is documented and found by name", "[scene][models]") {
  CHECK(model_book().size() >= 13);
  for (const ModelPage& page : model_book()) {
    CHECK(find_model(page.name) == &page);
    CHECK(!page.summary.empty());
  }
  CHECK(find_model("castle") == nullptr);
}

TEST_CASE("gable roof building", "[scene][models]") {
  const Environment env =
      one("model = \"gable_roof_building\"\nheading = 90.0\n"
          "size = { length = 14.0, width = 10.0, eave = 3.0, ridge = 6.0 }\n");
  const auto parts = parts_of(env, "m");
  check_solid(env, parts);
  CHECK(face_count(env, parts) == 7);
  const auto [lo, hi] = bounds_of(env, parts);
  // Heading 90: length runs east.
  CHECK(hi.x - lo.x == Approx(14.0));
  CHECK(hi.y - lo.y == Approx(10.0));
  CHECK(hi.z == Approx(6.0));
  int roof = 0;
  for (std::uint32_t f = env.objects[parts[0]].first_face; f < env.objects[parts[0]].first_face + 7;
       ++f)
    if (env.faces[f].normal.z > 0.1) {
      ++roof;
      // Roof planes rise 3 m over 5 m: normal (0, ±3, 5) / |.|.
      CHECK(env.faces[f].normal.z == Approx(5.0 / std::sqrt(34.0)));
    }
  CHECK(roof == 2);
}

TEST_CASE("hip roof building and its pyramid case", "[scene][models]") {
  const Environment env =
      one("model = \"hip_roof_building\"\n"
          "size = { length = 40.0, width = 20.0, eave = 6.0, ridge = 10.0 }\n");
  const auto parts = parts_of(env, "m");
  check_solid(env, parts);
  CHECK(face_count(env, parts) == 9);
  const auto [lo, hi] = bounds_of(env, parts);
  CHECK(hi.y - lo.y == Approx(40.0));  // heading 0: length runs north
  CHECK(hi.z == Approx(10.0));
  const Environment pyramid =
      one("model = \"hip_roof_building\"\nridge_length = 0.0\n"
          "size = { length = 10.0, width = 10.0, eave = 3.0, ridge = 8.0 }\n");
  check_solid(pyramid, parts_of(pyramid, "m"));
  CHECK(face_count(pyramid, parts_of(pyramid, "m")) == 9);
}

TEST_CASE("tank: facets, fill level tones and cylinder vertex normals", "[scene][models]") {
  const Environment env =
      one("model = \"tank\"\nfacets = 24\nfill = 0.25\n"
          "size = { diameter = 30.0, height = 14.0 }\n"
          "tones.liquid = { day_bright = 11, day_dark = 11, night_bright = 11, night_dark = 11 }\n"
          "tones.wall = { day_bright = 22, day_dark = 22, night_bright = 22, night_dark = 22 }\n");
  const auto parts = parts_of(env, "m");
  check_solid(env, parts);
  CHECK(face_count(env, parts) == 2 * 24 + 2);
  const auto [lo, hi] = bounds_of(env, parts);
  CHECK(hi.x - lo.x == Approx(30.0));  // a vertex at angle 0 and one at 180 degrees
  CHECK(hi.z == Approx(14.0));
  const Object& t = env.objects[parts[0]];
  int liquid = 0, wall = 0;
  for (std::uint32_t f = t.first_face; f < t.first_face + t.face_count; ++f) {
    const Face& face = env.faces[f];
    if (std::abs(face.normal.z) > 0.5) {
      CHECK(face.vertex_normals.empty());  // flat roof and floor
      continue;
    }
    REQUIRE(face.vertex_normals.size() == face.vertices.size());
    double top = -1e9;
    for (std::size_t k = 0; k < face.vertices.size(); ++k) {
      const dvec3 p = env.vertices[face.vertices[k]];
      const dvec3 radial = glm::normalize(dvec3(p.x, p.y, 0.0));
      CHECK(glm::length(face.vertex_normals[k]) == Approx(1.0));
      CHECK(glm::dot(face.vertex_normals[k], radial) ==
            Approx(1.0));  // the smooth cylinder's normal
      top = std::max(top, p.z);
    }
    if (face.tones.day_bright == 11.0f) {
      ++liquid;
      CHECK(top == Approx(0.25 * 14.0));  // below the liquid line
    } else {
      ++wall;
      CHECK(face.tones.day_bright == 22.0f);
    }
  }
  CHECK(liquid == 24);
  CHECK(wall == 24);
}

TEST_CASE("dome: sphere vertex normals point from the centre", "[scene][models]") {
  const Environment env =
      one("model = \"dome\"\nfacets = 12\nrings = 4\nsize = { diameter = 20.0, drum = 3.0 }\n");
  const auto parts = parts_of(env, "m");
  check_solid(env, parts);
  CHECK(face_count(env, parts) == 12 * 4 + 12 + 1);
  const auto [lo, hi] = bounds_of(env, parts);
  CHECK(hi.z == Approx(13.0));
  const dvec3 centre(0.0, 0.0, 3.0);
  const Object& d = env.objects[parts[0]];
  for (std::uint32_t f = d.first_face; f < d.first_face + d.face_count; ++f) {
    const Face& face = env.faces[f];
    if (face.vertex_normals.empty()) continue;
    for (std::size_t k = 0; k < face.vertices.size(); ++k) {
      const dvec3 p = env.vertices[face.vertices[k]];
      if (p.z < 3.0 + 1e-9) continue;          // the drum's corners at the springing line
      if (p.x == 0.0 && p.y == 0.0) continue;  // the crown, shared by every facet
      CHECK(glm::dot(face.vertex_normals[k], glm::normalize(p - centre)) == Approx(1.0));
    }
  }
}

TEST_CASE("pad and road are decals lifted above the ground", "[scene][models]") {
  const Environment pad = one("model = \"pad\"\nsize = { length = 60.0, width = 30.0 }\n");
  const auto p = parts_of(pad, "m");
  CHECK(pad.objects[p[0]].layer == Layer::decal);
  CHECK(closed(pad, p[0]));
  CHECK(pad.objects[p[0]].bounds_max.z == Approx(0.2));
  const Environment road =
      one("model = \"road\"\nheading = 90.0\npoints = [0.0, 0.0, 100.0, 0.0, 100.0, 50.0]\nwidth = "
          "8.0\n");
  const auto r = parts_of(road, "m");
  REQUIRE(r.size() == 1);
  CHECK(road.objects[r[0]].layer == Layer::decal);
  CHECK(road.objects[r[0]].face_count == 2);  // flat ground: one quad per segment
  for (std::uint32_t f = road.objects[r[0]].first_face; f < road.objects[r[0]].first_face + 2;
       ++f) {
    CHECK(road.faces[f].normal.z == Approx(1.0));  // seen from above
    for (std::uint32_t v : road.faces[f].vertices) CHECK(road.vertices[v].z == Approx(0.1));
  }
  const auto [lo, hi] = bounds_of(road, r);
  CHECK(lo.x == Approx(0.0).margin(1e-9));
  CHECK(hi.x == Approx(104.0));  // the mitred outer corner
  CHECK(lo.y == Approx(-4.0));
  CHECK(hi.y == Approx(50.0));
}

TEST_CASE("sign, lattice tower and missile launcher are convex parts that never interpenetrate",
          "[scene][models]") {
  const Environment sign =
      one("model = \"sign\"\nsize = { width = 4.0, height = 2.0, clearance = 2.0 }\n");
  const auto s = parts_of(sign, "m");
  CHECK(s.size() == 3);
  check_solid(sign, s);
  CHECK(bounds_of(sign, s).second.z == Approx(4.0));

  const Environment tower =
      one("model = \"lattice_tower\"\nlevels = 5\nmember = 0.3\nsize = { width = 6.0, height = "
          "30.0 }\n");
  const auto t = parts_of(tower, "m");
  CHECK(t.size() == 4 + 4 * 6 + 4 * 5);
  check_solid(tower, t);
  CHECK(face_count(tower, t) == 6 * static_cast<int>(t.size()));
  const auto [lo, hi] = bounds_of(tower, t);
  CHECK(hi.x - lo.x == Approx(6.0));
  CHECK(hi.y - lo.y == Approx(6.0));
  CHECK(hi.z == Approx(30.0));
  CHECK(tower.unseparated.empty());

  const Environment missile = one(
      "model = \"missile_launcher\"\nelevation = 30.0\nsize = { length = 12.0, diameter = 1.0 }\n");
  const auto m = parts_of(missile, "m");
  CHECK(m.size() == 3);
  check_solid(missile, m);
  CHECK(missile.unseparated.empty());
  // The missile's axis rises at the elevation: its bounds are longer than high by ~cot(30).
  const Object& body = missile.objects[m[2]];
  CHECK((body.bounds_max.z - body.bounds_min.z) > 0.4 * 12.0);
}

TEST_CASE("letters are built of convex parts that share faces", "[scene][models]") {
  for (const char* letter : {"A", "E", "O", "S", "I", "L", "T", "H"}) {
    INFO(letter);
    const Environment env = one(std::string("model = \"letter\"\nletter = \"") + letter +
                                "\"\nsize = { height = 40.0, width = 30.0, thickness = 6.0 }\n");
    const auto parts = parts_of(env, "m");
    check_solid(env, parts);
    CHECK(env.unseparated.empty());
    const auto [lo, hi] = bounds_of(env, parts);
    CHECK(hi.z == Approx(6.0));
    CHECK(hi.y - lo.y == Approx(40.0).epsilon(0.01));  // letter height along the heading (north)
    if (std::string("AEOSLTH").find(letter) != std::string::npos)
      CHECK(hi.x - lo.x == Approx(30.0).epsilon(0.01));
  }
  const Environment a =
      one("model = \"letter\"\nletter = \"A\"\nsize = { height = 40.0, width = 30.0, thickness = "
          "6.0 }\n");
  CHECK(parts_of(a, "m").size() == 3);
  const Environment e =
      one("model = \"letter\"\nletter = \"E\"\nsize = { height = 40.0, width = 30.0, thickness = "
          "6.0 }\n");
  CHECK(parts_of(e, "m").size() == 4);
}

TEST_CASE("prism: a non-convex outline is split into convex parts and reported",
          "[scene][models]") {
  const std::string l_shape =
      "model = \"prism\"\nheight = 5.0\n"
      "outline = [0.0, 0.0, 30.0, 0.0, 30.0, 10.0, 10.0, 10.0, 10.0, 30.0, 0.0, 30.0]\n";
  const CompiledScene c = compile_scene_report(
      read_toml_text(std::string(flat_ground) +
                         "[[object]]\nname = \"m\"\nat = { east = 0.0, north = 0.0 }\n" + l_shape,
                     "s.toml"));
  const auto parts = parts_of(c.env, "m");
  CHECK(parts.size() == 2);
  // Each part convex; together closed, with no wall where the two meet (6 + 1 + 1 faces
  // for the L's walls, top and floor, over the two parts).
  for (std::uint32_t o : parts) CHECK(convex_outward(c.env, o));
  CHECK(closed_together(c.env, parts));
  CHECK(face_count(c.env, parts) == 6 + 2 * 2);
  REQUIRE(c.report.notes.size() == 1);
  CHECK(c.report.notes[0].find("split into 2 convex parts") != std::string::npos);
  // Area is kept: the top faces' areas add up to the L's 500 m^2.
  double area = 0.0;
  for (std::uint32_t o : parts)
    for (std::uint32_t f = c.env.objects[o].first_face;
         f < c.env.objects[o].first_face + c.env.objects[o].face_count; ++f) {
      const Face& face = c.env.faces[f];
      if (face.normal.z < 0.5) continue;
      for (std::size_t k = 0; k < face.vertices.size(); ++k) {
        const dvec3 a = c.env.vertices[face.vertices[k]],
                    b = c.env.vertices[face.vertices[(k + 1) % face.vertices.size()]];
        area += 0.5 * (a.x * b.y - b.x * a.y);
      }
    }
  CHECK(area == Approx(500.0));
  CHECK(error_of(std::string(flat_ground) +
                 "[[object]]\nname = \"m\"\nat = { east = 0.0, north = 0.0 }\n"
                 "model = \"prism\"\nheight = 5.0\noutline = [0.0, 0.0, 10.0, 0.0, 0.0, 10.0, "
                 "12.0, 8.0]\n") == "s.toml:13:11: object[1].outline: the outline crosses itself");
}

TEST_CASE("placement by latitude and longitude and height above terrain", "[scene][models]") {
  const Environment env = compile_text(std::string(flat_ground) +
                                       "[[object]]\nmodel = \"box_building\"\nname = \"b\"\n"
                                       "at = { lat = 30.001, lon = -86.0 }\nheight = 2.0\n"
                                       "size = { length = 4.0, width = 4.0, height = 3.0 }\n");
  const Object& b = env.objects[1];
  // 0.001 degree of latitude at 30 N is about 110.85 m.
  CHECK(b.centroid.y == Approx(110.85).margin(0.1));
  CHECK(b.centroid.x == Approx(0.0).margin(1e-6));
  CHECK(b.bounds_min.z == Approx(2.0));
  CHECK(b.bounds_max.z == Approx(5.0));
}

TEST_CASE("model parameters out of range or missing name the key", "[scene][models][errors]") {
  const std::string head =
      std::string(flat_ground) + "[[object]]\nname = \"m\"\nat = { east = 0.0, north = 0.0 }\n";
  CHECK(error_of(head +
                 "model = \"tank\"\nfacets = 3\nsize = { diameter = 30.0, height = 14.0 }\n") ==
        "s.toml:12:10: object[1].facets: value 3 is out of range: must be between 6 and 256");
  CHECK(error_of(head + "model = \"tank\"\nsize = { diameter = 30.0 }\n") ==
        "s.toml:12:8: object[1].size.height: required key is missing");
  CHECK(error_of(head + "model = \"gable_roof_building\"\nsize = { length = 4.0, width = 4.0, eave "
                        "= 5.0, ridge = 3.0 }\n") ==
        "s.toml:12:57: object[1].size.ridge: must be higher than eave");
  CHECK(error_of(head + "model = \"letter\"\nletter = \"Q\"\nsize = { height = 4.0, width = 4.0, "
                        "thickness = 1.0 }\n") ==
        "s.toml:12:10: object[1].letter: must be one of A E O S I L T H");
  CHECK(error_of(
            head +
            "model = \"box_building\"\nsize = { length = 4.0, width = 4.0, height = 3.0 }\n"
            "tones.glass = { day_bright = 1, day_dark = 1, night_bright = 1, night_dark = 1 }\n") ==
        "s.toml:13:7: object[1].tones.glass: unknown key");
}

TEST_CASE("docs/model-book.md has every page's header comment", "[scene][models][docs]") {
  std::ifstream doc_file(source_dir() / "docs/model-book.md");
  REQUIRE(doc_file);
  const std::string doc((std::istreambuf_iterator<char>(doc_file)),
                        std::istreambuf_iterator<char>());
  for (const ModelPage& page : model_book()) {
    const std::string name(page.name);
    INFO(name);
    CHECK(doc.find("## `" + name + "`") != std::string::npos);
    std::ifstream src(source_dir() / "src/scene/models" / (name + ".cpp"));
    REQUIRE(src);
    std::string line;
    while (std::getline(src, line) && line.rfind("///", 0) == 0) {
      const std::string text = line.size() > 4 ? line.substr(4) : "";
      if (!text.empty()) CHECK(doc.find(text) != std::string::npos);
    }
  }
}
