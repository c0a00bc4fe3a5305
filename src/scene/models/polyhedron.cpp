/// Model book page `polyhedron`: a custom closed solid given as vertices and faces.
///
///     vertices = [0,0,0,  10,0,0,  10,8,0,  0,8,0,  5,4,6]   # x, y, z triples, local metres
///     normals  = [ ... ]   # optional: one unit vertex normal triple per vertex (curvature)
///     [[object.face]]
///     corners = [0, 3, 2, 1]   # vertex indices, counter-clockwise seen from outside
///     group   = "roof"         # tone group (default "surface")
///     tones.<group> = { ... }  # tones of each group used (default 180/120/100/90)
///
/// The compiler computes each face's plane and outward normal and checks: at least three
/// distinct corners, planarity (within 1e-6 m), a non-zero area, closedness (every edge
/// shared by exactly two faces, in opposite directions: a face wound the other way from
/// its neighbour is named), and an outward winding (positive volume). A non-convex face
/// is split into convex faces in its plane, and reported. A non-convex solid is kept as
/// one part and warned about: give it as several convex objects if priority matters.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "scene/shapes.hpp"

namespace aeoss {

namespace {

std::vector<dvec3> triples(const TomlTable& object, std::string_view key) {
  const std::vector<double> v = object.number_array(key);
  if (v.size() % 3 != 0) object.fail(key, "needs x, y, z triples");
  std::vector<dvec3> out;
  for (std::size_t i = 0; i < v.size(); i += 3) out.emplace_back(v[i], v[i + 1], v[i + 2]);
  return out;
}

}  // namespace

ModelPage polyhedron_page() {
  return {
      "polyhedron", "custom closed solid from vertices and faces", Layer::solid,
      [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
        const std::vector<dvec3> vertices = triples(object, "vertices");
        if (vertices.size() < 4) object.fail("vertices", "a solid needs at least four vertices");
        std::vector<dvec3> normals;
        if (object.has("normals")) {
          normals = triples(object, "normals");
          if (normals.size() != vertices.size())
            object.fail("normals", "needs one normal per vertex");
          for (const dvec3& n : normals)
            if (!(glm::length(n) > 1e-9)) object.fail("normals", "a normal has zero length");
        }
        const std::vector<TomlTable> faces = object.tables("face");
        if (faces.size() < 4) object.fail("face", "a closed solid needs at least four faces");
        struct Polygon {
          std::vector<std::size_t> corners;
          FourTones tones;
          dvec3 normal;
        };
        std::vector<Polygon> polygons;
        std::map<std::string, FourTones> group_tones;
        std::map<std::pair<std::size_t, std::size_t>, std::size_t> edges;  // directed edge -> face
        double volume6 = 0.0;
        for (std::size_t f = 0; f < faces.size(); ++f) {
          const TomlTable& face = faces[f];
          const std::vector<double> c =
              face.number_array("corners", {0.0, static_cast<double>(vertices.size() - 1)});
          const std::string group = face.string_or("group", "surface");
          face.finish();
          Polygon poly;
          for (double x : c) {
            if (x != std::floor(x)) face.fail("corners", "vertex indices must be integers");
            poly.corners.push_back(static_cast<std::size_t>(x));
          }
          if (std::set<std::size_t>(poly.corners.begin(), poly.corners.end()).size() !=
                  poly.corners.size() ||
              poly.corners.size() < 3)
            face.fail("corners", "a face needs at least three distinct corners");
          dvec3 n(0.0), centre(0.0);
          for (std::size_t i = 0; i < poly.corners.size(); ++i) {
            const dvec3& a = vertices[poly.corners[i]];
            const dvec3& b = vertices[poly.corners[(i + 1) % poly.corners.size()]];
            n += glm::cross(a, b);
            centre += a;
          }
          if (!(glm::length(n) > 1e-12)) face.fail("corners", "degenerate face (zero area)");
          poly.normal = glm::normalize(n);
          centre /= static_cast<double>(poly.corners.size());
          for (std::size_t k : poly.corners)
            if (std::abs(glm::dot(poly.normal, vertices[k] - centre)) >
                SolidBuilder::planarity_tolerance)
              face.fail("corners",
                        "face is not planar (vertex " + std::to_string(k) + " is off its plane)");
          volume6 += glm::dot(centre, n) * 1.0;  // sum of (centre . area normal) = 3 * volume
          for (std::size_t i = 0; i < poly.corners.size(); ++i) {
            const auto e =
                std::make_pair(poly.corners[i], poly.corners[(i + 1) % poly.corners.size()]);
            const auto [it, fresh] = edges.emplace(e, f);
            if (!fresh)
              face.fail("corners", "face " + std::to_string(f + 1) +
                                       " is wound the same way as face " +
                                       std::to_string(it->second + 1) +
                                       " along their shared edge " + std::to_string(e.first) + "-" +
                                       std::to_string(e.second) + ": one of them is inverted");
          }
          if (!group_tones.count(group))
            group_tones[group] = read_tone_group_or(object, group, {180, 120, 100, 90});
          poly.tones = group_tones[group];
          polygons.push_back(poly);
        }
        finish_tones(object);
        for (const auto& [e, f] : edges)
          if (!edges.count({e.second, e.first}))
            faces[f].fail("corners", "open solid: edge " + std::to_string(e.first) + "-" +
                                         std::to_string(e.second) + " of face " +
                                         std::to_string(f + 1) + " has no neighbouring face");
        if (volume6 <= 0.0)
          object.fail(
              "face",
              "faces are wound clockwise seen from outside (the solid's volume is negative)");

        bool convex = true;
        for (const Polygon& poly : polygons) {
          const double offset = glm::dot(poly.normal, vertices[poly.corners[0]]);
          for (const dvec3& v : vertices)
            if (glm::dot(poly.normal, v) - offset > 1e-6) convex = false;
        }
        if (!convex)
          out.warn(
              "non-convex solid kept as one part: its faces may be misordered; give it as convex "
              "objects");

        int split = 0;
        for (const Polygon& poly : polygons) {
          // Face-plane coordinates for the convexity test and split.
          const dvec3 n = poly.normal;
          const dvec3 e1 = glm::normalize(std::abs(n.z) < 0.9 ? glm::cross(dvec3(0, 0, 1), n)
                                                              : glm::cross(dvec3(1, 0, 0), n));
          const dvec3 e2 = glm::cross(n, e1);
          std::vector<dvec2> flat;
          for (std::size_t k : poly.corners)
            flat.emplace_back(glm::dot(vertices[k], e1), glm::dot(vertices[k], e2));
          const auto pieces = convex_pieces(flat);
          if (pieces.empty())
            faces[static_cast<std::size_t>(&poly - polygons.data())].fail("corners",
                                                                          "face crosses itself");
          if (pieces.size() > 1) ++split;
          for (const auto& piece : pieces) {
            std::vector<dvec3> corners, corner_normals;
            for (const dvec2& q : piece) {
              const auto k = poly.corners[static_cast<std::size_t>(
                  std::find(flat.begin(), flat.end(), q) - flat.begin())];
              corners.push_back(place.to_enu(vertices[k]));
              if (!normals.empty()) corner_normals.push_back(place.direction(normals[k]));
            }
            out.add_face(corners, poly.tones, corner_normals);
          }
        }
        if (split > 0)
          out.note(std::to_string(split) + " non-convex face(s) split into convex faces");
      }};
}

}  // namespace aeoss
