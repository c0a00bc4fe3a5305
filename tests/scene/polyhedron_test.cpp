// Custom solids: validation of good and bad polyhedra.
#include <catch2/catch.hpp>

#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

// A 10 x 8 x 4 box (lines 8-23 of the scene text).
const char* box_vertices =
    "vertices = [0,0,0, 10,0,0, 10,8,0, 0,8,0, 0,0,4, 10,0,4, 10,8,4, 0,8,4]\n";
const char* box_faces[] = {"[0, 3, 2, 1]", "[4, 5, 6, 7]", "[0, 1, 5, 4]",
                           "[1, 2, 6, 5]", "[2, 3, 7, 6]", "[3, 0, 4, 7]"};

std::string solid(const std::string& vertices, const std::vector<std::string>& faces,
                  const std::string& extra = "") {
  std::string s =
      std::string(flat_ground) +
      "[[object]]\nmodel = \"polyhedron\"\nname = \"p\"\nat = { east = 0.0, north = 0.0 }\n" +
      vertices + extra;
  for (const std::string& f : faces) s += "[[object.face]]\ncorners = " + f + "\n";
  return s;
}

std::vector<std::string> box() { return {std::begin(box_faces), std::end(box_faces)}; }

}  // namespace

TEST_CASE("a good polyhedron compiles with outward planes", "[scene][polyhedron]") {
  const Environment env = compile_text(solid(box_vertices, box()));
  const auto parts = parts_of(env, "p");
  REQUIRE(parts.size() == 1);
  CHECK(env.objects[parts[0]].face_count == 6);
  CHECK(closed(env, parts[0]));
  CHECK(convex_outward(env, parts[0]));
  const auto [lo, hi] = bounds_of(env, parts);
  CHECK(hi.y - lo.y == Approx(10.0));  // local x runs north at heading 0
  CHECK(hi.x - lo.x == Approx(8.0));
  CHECK(hi.z == Approx(4.0));
}

TEST_CASE("vertex normals of a polyhedron are kept per corner", "[scene][polyhedron]") {
  const std::string normals =
      "normals = [0,0,-1, 0,0,-1, 0,0,-1, 0,0,-1, 0,0,2, 0,0,2, 0,0,2, 0,0,2]\n";
  const Environment env = compile_text(solid(box_vertices, box(), normals));
  const Face& top = env.faces[env.objects[1].first_face + 1];
  REQUIRE(top.vertex_normals.size() == 4);
  for (const dvec3& n : top.vertex_normals) CHECK(n.z == Approx(1.0));  // normalized
}

TEST_CASE("bad polyhedra fail naming the face", "[scene][polyhedron][errors]") {
  auto faces = box();
  faces[3] = "[1, 2, 6, 5, 5]";
  CHECK(error_of(solid(box_vertices, faces)) ==
        "s.toml:20:11: object[1].face[4].corners: a face needs at least three distinct corners");

  faces = box();
  faces[3] = "[5, 6, 2, 1]";  // one face turned inside out
  CHECK(error_of(solid(box_vertices, faces))
            .find("object[1].face[4].corners: face 4 is wound the same way as face") !=
        std::string::npos);

  faces = box();
  faces.pop_back();  // open
  CHECK(error_of(solid(box_vertices, faces)).find("open solid: edge") != std::string::npos);

  const std::vector<std::string> inverted{"[1, 2, 3, 0]", "[7, 6, 5, 4]", "[4, 5, 1, 0]",
                                          "[5, 6, 2, 1]", "[6, 7, 3, 2]", "[7, 4, 0, 3]"};
  CHECK(error_of(solid(box_vertices, inverted)) ==
        "s.toml:13:1: object[1].face: faces are wound clockwise seen from outside (the solid's "
        "volume is negative)");

  const std::string bent =
      "vertices = [0,0,0, 10,0,0, 10,8,0, 0,8,0, 0,0,4, 10,0,4, 10,8,5, 0,8,4]\n";
  CHECK(error_of(solid(bent, box())).find("object[1].face[2].corners: face is not planar") !=
        std::string::npos);

  const std::string flat =
      "vertices = [0,0,0, 10,0,0, 20,0,0, 0,8,0, 0,0,4, 10,0,4, 10,8,4, 0,8,4]\n";
  faces = box();
  faces[0] = "[0, 1, 2]";
  CHECK(error_of(solid(flat, faces)).find("degenerate face (zero area)") != std::string::npos);

  CHECK(error_of(solid("vertices = [0,0,0, 1,0]\n", box())) ==
        "s.toml:12:12: object[1].vertices: needs x, y, z triples");
  faces = box();
  faces[0] = "[0, 3, 2, 9]";
  CHECK(error_of(solid(box_vertices, faces)) ==
        "s.toml:14:21: object[1].face[1].corners[3]: value 9 is out of range: must be between 0 "
        "and 7");
}

TEST_CASE("a non-convex polyhedron is kept and warned about; a non-convex face is split",
          "[scene][polyhedron]") {
  // An L-shaped prism: 8 + 4 ... vertices: bottom L at z=0 (0-5), top L at z=3 (6-11).
  const std::string v =
      "vertices = [0,0,0, 20,0,0, 20,10,0, 10,10,0, 10,20,0, 0,20,0, "
      "0,0,3, 20,0,3, 20,10,3, 10,10,3, 10,20,3, 0,20,3]\n";
  std::vector<std::string> faces{"[0, 5, 4, 3, 2, 1]", "[6, 7, 8, 9, 10, 11]"};
  for (int k = 0; k < 6; ++k) {
    const int a = k, b = (k + 1) % 6;
    faces.push_back("[" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                    std::to_string(b + 6) + ", " + std::to_string(a + 6) + "]");
  }
  const CompiledScene c = compile_scene_report(read_toml_text(solid(v, faces), "s.toml"));
  REQUIRE(c.report.warnings.size() == 1);
  CHECK(c.report.warnings[0].find("non-convex solid kept as one part") != std::string::npos);
  REQUIRE(c.report.notes.size() == 1);
  CHECK(c.report.notes[0].find("2 non-convex face(s) split into convex faces") !=
        std::string::npos);
  const auto parts = parts_of(c.env, "p");
  CHECK(closed(c.env, parts[0]));  // the split runs along a diagonal, used once each way
  for (std::uint32_t f = c.env.objects[parts[0]].first_face;
       f < c.env.objects[parts[0]].first_face + c.env.objects[parts[0]].face_count; ++f) {
    const Face& face = c.env.faces[f];
    // Every face is convex: each corner turns the same way about the normal.
    for (std::size_t k = 0; k < face.vertices.size(); ++k) {
      const dvec3 a = c.env.vertices[face.vertices[k]];
      const dvec3 b = c.env.vertices[face.vertices[(k + 1) % face.vertices.size()]];
      const dvec3 d = c.env.vertices[face.vertices[(k + 2) % face.vertices.size()]];
      CHECK(glm::dot(glm::cross(b - a, d - b), face.normal) >= -1e-9);
    }
  }
}
