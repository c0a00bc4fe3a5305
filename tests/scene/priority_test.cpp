// Priority: the order of the separating-plane tree against an independent brute force —
// rays from random viewpoints through the clusters' surfaces, intersected with the
// convex solids themselves — and the reporting of clusters no plane separates.
#include "scene/priority.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

/// Entry distance of the ray o + t d (t >= 0) into a convex object, or infinity.
double entry(const Environment& env, std::uint32_t object, const dvec3& o, const dvec3& d) {
  const Object& obj = env.objects[object];
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f) {
    const Face& face = env.faces[f];
    const double denom = glm::dot(face.normal, d), dist = face.offset - glm::dot(face.normal, o);
    if (std::abs(denom) < 1e-15) {
      if (dist < 0) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double t = dist / denom;
    if (denom < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

bool inside(const Environment& env, std::uint32_t object, const dvec3& p) {
  const Object& obj = env.objects[object];
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
    if (glm::dot(env.faces[f].normal, p) - env.faces[f].offset > 0.0) return false;
  return true;
}

/// A random point on a random face of the object.
dvec3 surface_point(const Environment& env, std::uint32_t object, std::mt19937_64& rng) {
  const Object& obj = env.objects[object];
  const Face& face = env.faces[obj.first_face + rng() % obj.face_count];
  std::vector<double> w(face.vertices.size());
  double sum = 0.0;
  for (double& x : w) sum += (x = std::uniform_real_distribution<double>(0.01, 1.0)(rng));
  dvec3 p(0.0);
  for (std::size_t k = 0; k < w.size(); ++k) p += w[k] / sum * env.vertices[face.vertices[k]];
  return p;
}

std::string random_scene(std::mt19937_64& rng, int boxes) {
  std::ostringstream s;
  s << flat_ground;
  std::uniform_real_distribution<double> pos(-150.0, 150.0), len(4.0, 30.0), hgt(3.0, 40.0),
      head(0.0, 180.0);
  std::vector<std::pair<dvec2, double>> placed;  // centre, radius: keep the boxes apart
  const char* models[] = {"box_building", "hip_roof_building", "tank"};
  int n = 0;
  while (n < boxes) {
    const double l = len(rng), w = len(rng), r = 0.5 * std::hypot(l, w);
    const dvec2 c(pos(rng), pos(rng));
    bool clear = true;
    for (const auto& [pc, pr] : placed) clear = clear && glm::length(pc - c) > pr + r + 0.5;
    if (!clear) continue;
    placed.emplace_back(c, r);
    const char* model = models[n % 3];
    const double h = hgt(rng);
    s << "[[object]]\nmodel = \"" << model << "\"\nname = \"o" << n << "\"\nat = { east = " << c.x
      << ", north = " << c.y << " }\nheading = " << head(rng) << "\n";
    if (n % 3 == 0)
      s << "size = { length = " << l << ", width = " << w << ", height = " << h << " }\n";
    if (n % 3 == 1)
      s << "size = { length = " << std::max(l, w) << ", width = " << std::min(l, w)
        << ", eave = " << h << ", ridge = " << h + 4 << " }\n";
    if (n % 3 == 2)
      s << "facets = 16\nsize = { diameter = " << std::min(l, w) << ", height = " << h << " }\n";
    ++n;
  }
  // Touching convex parts: a letter and a lattice tower, away from the boxes.
  s << "[[object]]\nmodel = \"letter\"\nname = \"s\"\nletter = \"S\"\nat = { east = 220.0, north = "
       "0.0 }\n"
       "size = { height = 40.0, width = 30.0, thickness = 6.0 }\n";
  s << "[[object]]\nmodel = \"lattice_tower\"\nname = \"t\"\nlevels = 3\nat = { east = -220.0, "
       "north = 0.0 }\n"
       "size = { width = 6.0, height = 20.0 }\n";
  return s.str();
}

}  // namespace

TEST_CASE("the separating-plane tree orders clusters as the exact depth order does",
          "[scene][priority]") {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 3; ++trial) {
    const Environment env = compile_text(random_scene(rng, 25));
    REQUIRE(!env.priority.empty());
    CHECK(env.unseparated.empty());
    CHECK(env.clusters.size() == env.objects.size());
    // Every plane has its subtree's clusters on the side it says.
    std::function<void(int, std::vector<std::pair<int, bool>>&)> walk =
        [&](int id, std::vector<std::pair<int, bool>>& path) {
          const PriorityNode& node = env.priority[static_cast<std::size_t>(id)];
          if (node.is_leaf()) {
            for (std::uint32_t c : node.clusters)
              for (const auto& [p, front] : path) {
                const PriorityNode& split = env.priority[static_cast<std::size_t>(p)];
                const Object& o = env.objects[env.clusters[c].objects[0]];
                for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count; ++f)
                  for (std::uint32_t v : env.faces[f].vertices) {
                    const double s = glm::dot(split.normal, env.vertices[v]) - split.offset;
                    CHECK((front ? s >= -1e-6 : s <= 1e-6));
                  }
              }
            return;
          }
          path.emplace_back(id, true);
          walk(node.front, path);
          path.back().second = false;
          walk(node.back, path);
          path.pop_back();
        };
    std::vector<std::pair<int, bool>> path;
    walk(0, path);

    std::uniform_real_distribution<double> ex(-320.0, 320.0), ez(1.0, 400.0);
    int compared = 0;
    for (int view = 0; view < 60; ++view) {
      const dvec3 eye(ex(rng), ex(rng), ez(rng));
      bool free = true;
      for (std::uint32_t o = 1; o < env.objects.size(); ++o) free = free && !inside(env, o, eye);
      if (!free) continue;
      const std::vector<std::uint32_t> order = priority_order(env, eye);
      std::vector<int> rank(env.clusters.size(), -1);
      for (std::size_t k = 0; k < order.size(); ++k) rank[order[k]] = static_cast<int>(k);
      for (int ray = 0; ray < 400; ++ray) {
        const std::uint32_t a = 1 + static_cast<std::uint32_t>(rng() % (env.objects.size() - 1));
        const dvec3 d = surface_point(env, a, rng) - eye;
        const double ta = entry(env, a, eye, d);
        // The first solid the ray enters, by brute force over every solid.
        for (std::uint32_t b = 1; b < env.objects.size(); ++b) {
          if (b == a) continue;
          const double tb = entry(env, b, eye, d);
          if (!std::isfinite(tb) || !std::isfinite(ta) || std::abs(tb - ta) < 1e-6) continue;
          ++compared;
          const std::uint32_t nearer = tb < ta ? b : a, farther = tb < ta ? a : b;
          INFO("eye " << eye.x << " " << eye.y << " " << eye.z << ": " << env.objects[nearer].name
                      << " hides " << env.objects[farther].name);
          CHECK(rank[env.objects[nearer].cluster] < rank[env.objects[farther].cluster]);
        }
      }
    }
    CHECK(compared > 200);
  }
}

TEST_CASE("each cluster holds its faces' distinct corners, lowest first", "[scene][priority]") {
  std::mt19937_64 rng(77);
  // Solids of several shapes, one sunk into the ground, a decal and the terrain.
  std::string text = random_scene(rng, 12);
  text +=
      "[[object]]\nmodel = \"pad\"\nname = \"p\"\nat = { east = 0.0, north = 260.0 }\n"
      "size = { length = 30.0, width = 20.0 }\n"
      "[[object]]\nmodel = \"box_building\"\nname = \"sunk\"\nat = { east = 40.0, north "
      "= 260.0 }\nheight = -0.3\nsize = { length = 8.0, width = 6.0, height = 5.0 }\n";
  const Environment env = compile_text(text);
  REQUIRE(env.clusters.size() == env.objects.size());
  int corners = 0;
  for (const Cluster& c : env.clusters) {
    std::set<std::uint32_t> expected;  // by brute force over the faces
    for (const std::uint32_t o : c.objects)
      for (std::uint32_t f = env.objects[o].first_face;
           f < env.objects[o].first_face + env.objects[o].face_count; ++f)
        expected.insert(env.faces[f].vertices.begin(), env.faces[f].vertices.end());
    INFO("cluster " << c.name);
    CHECK(std::set<std::uint32_t>(c.corners.begin(), c.corners.end()) == expected);
    CHECK(c.corners.size() == expected.size());
    for (std::size_t k = 1; k < c.corners.size(); ++k)
      CHECK(env.vertices[c.corners[k - 1]].z <= env.vertices[c.corners[k]].z);
    corners += static_cast<int>(c.corners.size());
  }
  CHECK(corners > 200);
}

TEST_CASE("interpenetrating objects are reported by name and location and still render",
          "[scene][priority]") {
  const CompiledScene c = compile_scene_report(read_toml_text(
      std::string(flat_ground) +
          "[[object]]\nmodel = \"box_building\"\nname = \"a\"\nat = { east = 0.0, north = 0.0 }\n"
          "size = { length = 10.0, width = 10.0, height = 10.0 }\n"
          "[[object]]\nmodel = \"box_building\"\nname = \"b\"\nat = { east = 4.0, north = 4.0 "
          "}\nheading = 45.0\n"
          "size = { length = 10.0, width = 10.0, height = 6.0 }\n"
          "[[object]]\nmodel = \"box_building\"\nname = \"far\"\nat = { east = 100.0, north = 0.0 "
          "}\n"
          "size = { length = 10.0, width = 10.0, height = 6.0 }\n",
      "s.toml"));
  REQUIRE(c.env.unseparated.size() == 1);
  CHECK(c.env.clusters[c.env.unseparated[0].a].name == "a");
  CHECK(c.env.clusters[c.env.unseparated[0].b].name == "b");
  REQUIRE(c.report.warnings.size() == 1);
  CHECK(c.report.warnings[0] ==
        "s.toml:8:1: object \"a\" interpenetrates \"b\" (s.toml:13:1): no plane separates them; "
        "they render, ordered by distance");
  CHECK(c.env.objects.size() == 4);
  CHECK(!separable(c.env, 1, 2));
  CHECK(separable(c.env, 1, 3));
}

TEST_CASE("decals and terrain stay out of the tree: they are ordered by layer",
          "[scene][priority]") {
  const Environment env = compile_text(
      std::string(flat_ground) +
      "[[object]]\nmodel = \"pad\"\nname = \"p\"\nat = { east = 0.0, north = 0.0 }\n"
      "size = { length = 10.0, width = 10.0 }\n"
      "[[object]]\nmodel = \"box_building\"\nname = \"a\"\nat = { east = 0.0, north = 0.0 }\n"
      "height = 0.2\nsize = { length = 4.0, width = 4.0, height = 4.0 }\n");
  CHECK(env.clusters.size() == 3);
  CHECK(env.clusters[0].layer == Layer::terrain);
  CHECK(env.clusters[1].layer == Layer::decal);
  const std::vector<std::uint32_t> order = priority_order(env, {0.0, -50.0, 20.0});
  CHECK(order == std::vector<std::uint32_t>{2});
}

TEST_CASE("overlapping decals are warned about; touching ones are not", "[scene][priority]") {
  const std::string roads = std::string(flat_ground) +
                            "[[object]]\nmodel = \"road\"\nname = \"r1\"\nat = { east = 0.0, north "
                            "= 0.0 }\nheading = 90.0\n"
                            "points = [0.0, 0.0, 100.0, 0.0]\nwidth = 10.0\n"
                            "[[object]]\nmodel = \"road\"\nname = \"r2\"\nat = { east = 0.0, north "
                            "= 0.0 }\nheading = 90.0\n"
                            "points = [100.0, 0.0, 200.0, 0.0]\nwidth = 10.0\n";
  CHECK(compile_scene_report(read_toml_text(roads, "s.toml")).report.warnings.empty());
  const std::string crossing = roads +
                               "[[object]]\nmodel = \"road\"\nname = \"r3\"\nat = { east = 0.0, "
                               "north = 0.0 }\nheading = 90.0\n"
                               "points = [50.0, -50.0, 50.0, 50.0]\nwidth = 10.0\n";
  const CompiledScene c = compile_scene_report(read_toml_text(crossing, "s.toml"));
  REQUIRE(c.report.warnings.size() == 1);
  CHECK(c.report.warnings[0] ==
        "s.toml:8:1: decal \"r1\" overlaps decal \"r3\" (s.toml:22:1): which is on top depends on "
        "the view");
}
