#pragma once
// Geometry checks shared by the scene tests, written from the face lists alone (not from
// the compiler's own bookkeeping).
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "scene/scene.hpp"

namespace aeoss::test {

inline const char* flat_ground = R"(
[scene]
name = "t"
origin = { lat = 30.0, lon = -86.0, height = 5.0 }
[terrain]
size = { east = 1000.0, north = 1000.0 }
tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }
)";

inline Environment compile_text(const std::string& text, const std::string& file = "s.toml") {
  return compile_scene(read_toml_text(text, file));
}

inline std::string error_of(const std::string& text, const std::string& file = "s.toml") {
  try {
    compile_text(text, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Objects whose name is `name` or one of its parts (`name#k`).
inline std::vector<std::uint32_t> parts_of(const Environment& env, const std::string& name) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t o = 0; o < env.objects.size(); ++o)
    if (env.objects[o].name == name || env.objects[o].name.rfind(name + "#", 0) == 0)
      out.push_back(o);
  return out;
}

inline int face_count(const Environment& env, const std::vector<std::uint32_t>& parts) {
  int n = 0;
  for (std::uint32_t o : parts) n += static_cast<int>(env.objects[o].face_count);
  return n;
}

/// Every directed edge of the object appears once, and its reverse once: closed and
/// consistently wound.
inline bool closed(const Environment& env, std::uint32_t object) {
  const Object& obj = env.objects[object];
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f) {
    const auto& v = env.faces[f].vertices;
    for (std::size_t i = 0; i < v.size(); ++i) ++edges[{v[i], v[(i + 1) % v.size()]}];
  }
  for (const auto& [e, count] : edges)
    if (count != 1 || !edges.count({e.second, e.first})) return false;
  return true;
}

/// The parts together are closed: every directed edge of their faces meets its reverse
/// in another face of theirs (by position, within `tolerance` metres), once. Parts that
/// share a side without a face there, as the pieces of a split outline do, pass; a crack
/// or a missing face does not.
inline bool closed_together(const Environment& env, const std::vector<std::uint32_t>& parts,
                            double tolerance = 1e-6) {
  std::vector<std::pair<dvec3, dvec3>> edges;
  for (std::uint32_t o : parts)
    for (std::uint32_t f = env.objects[o].first_face;
         f < env.objects[o].first_face + env.objects[o].face_count; ++f) {
      const auto& v = env.faces[f].vertices;
      for (std::size_t i = 0; i < v.size(); ++i)
        edges.emplace_back(env.vertices[v[i]], env.vertices[v[(i + 1) % v.size()]]);
    }
  auto same = [&](const dvec3& a, const dvec3& b) { return glm::length(a - b) <= tolerance; };
  for (const auto& [a, b] : edges) {
    int reverse = 0;
    for (const auto& [c, d] : edges) reverse += same(a, d) && same(b, c);
    if (reverse != 1) return false;
  }
  return true;
}

/// Every vertex of the object lies on or behind every face's plane: convex, with the
/// normals outward. Also checks each face is planar and its normal a unit vector.
inline bool convex_outward(const Environment& env, std::uint32_t object) {
  const Object& obj = env.objects[object];
  std::set<std::uint32_t> vs;
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
    vs.insert(env.faces[f].vertices.begin(), env.faces[f].vertices.end());
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f) {
    const Face& face = env.faces[f];
    if (std::abs(glm::length(face.normal) - 1.0) > 1e-12) return false;
    for (std::uint32_t v : face.vertices)
      if (std::abs(glm::dot(face.normal, env.vertices[v]) - face.offset) > 1e-6) return false;
    for (std::uint32_t v : vs)
      if (glm::dot(face.normal, env.vertices[v]) - face.offset > 1e-6) return false;
  }
  return true;
}

/// Bounds over several parts.
inline std::pair<dvec3, dvec3> bounds_of(const Environment& env,
                                         const std::vector<std::uint32_t>& parts) {
  dvec3 lo(1e300), hi(-1e300);
  for (std::uint32_t o : parts)
    for (std::uint32_t f = env.objects[o].first_face;
         f < env.objects[o].first_face + env.objects[o].face_count; ++f)
      for (std::uint32_t v : env.faces[f].vertices) {
        lo = glm::min(lo, env.vertices[v]);
        hi = glm::max(hi, env.vertices[v]);
      }
  return {lo, hi};
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

}  // namespace aeoss::test
