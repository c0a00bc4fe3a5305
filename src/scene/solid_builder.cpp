#include "scene/solid_builder.hpp"

#include <cmath>
#include <set>

namespace aeoss {

SolidBuilder::SolidBuilder(Environment& env, std::uint32_t object, SourceLocation where,
                           std::string key)
    : env_(env), object_(object), where_(std::move(where)), key_(std::move(key)) {}

void SolidBuilder::add_face(const std::vector<dvec3>& corners, const FourTones& tones) {
  if (corners.size() < 3) throw InputError(where_, key_, "a face needs at least 3 corners");
  // Newell's method: robust normal of a (nearly) planar polygon, length = 2 * area.
  dvec3 n(0.0);
  dvec3 centre(0.0);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const dvec3& a = corners[i];
    const dvec3& b = corners[(i + 1) % corners.size()];
    n += dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    centre += a;
  }
  centre /= static_cast<double>(corners.size());
  const double twice_area = glm::length(n);
  if (!(twice_area > 1e-12)) throw InputError(where_, key_, "degenerate face (zero area)");
  Face face;
  face.normal = n / twice_area;
  face.offset = glm::dot(face.normal, centre);
  for (const dvec3& c : corners) {
    if (std::abs(glm::dot(face.normal, c) - face.offset) > planarity_tolerance)
      throw InputError(where_, key_, "face is not planar");
  }
  face.tones = tones;
  face.object = object_;
  for (const dvec3& c : corners) {
    const auto [it, added] =
        shared_.try_emplace({c.x, c.y, c.z}, static_cast<std::uint32_t>(env_.vertices.size()));
    if (added) env_.vertices.push_back(c);
    face.vertices.push_back(it->second);
  }
  env_.faces.push_back(std::move(face));
}

void finish_object(Environment& env, std::uint32_t object) {
  Object& obj = env.objects[object];
  bool first = true;
  obj.face_count = 0;
  std::set<std::uint32_t> seen;
  dvec3 sum(0.0);
  for (std::uint32_t f = 0; f < env.faces.size(); ++f) {
    if (env.faces[f].object != object) continue;
    if (obj.face_count == 0) obj.first_face = f;
    ++obj.face_count;
    for (std::uint32_t v : env.faces[f].vertices) {
      const dvec3& p = env.vertices[v];
      if (first) {
        obj.bounds_min = obj.bounds_max = p;
        first = false;
      }
      obj.bounds_min = glm::min(obj.bounds_min, p);
      obj.bounds_max = glm::max(obj.bounds_max, p);
      if (seen.insert(v).second) sum += p;
    }
  }
  obj.centroid = seen.empty() ? dvec3(0.0) : sum / static_cast<double>(seen.size());
}

}  // namespace aeoss
