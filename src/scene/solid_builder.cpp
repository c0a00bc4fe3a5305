#include "scene/solid_builder.hpp"

#include <algorithm>
#include <cmath>

namespace aeoss {

SolidBuilder::SolidBuilder(Environment& env, std::string name, Layer layer, SourceLocation where,
                           std::string key)
    : env_(env),
      name_(std::move(name)),
      layer_(layer),
      where_(std::move(where)),
      key_(std::move(key)) {
  open_object();
}

SolidBuilder::SolidBuilder(Environment& env, std::uint32_t object, SourceLocation where,
                           std::string key)
    : env_(env),
      name_(env.objects.at(object).name),
      layer_(env.objects[object].layer),
      where_(std::move(where)),
      key_(std::move(key)) {
  env_.objects[object].first_face = static_cast<std::uint32_t>(env_.faces.size());
  env_.objects[object].face_count = 0;
  parts_.push_back(object);
}

void SolidBuilder::fail(const std::string& what) const { throw InputError(where_, key_, what); }

void SolidBuilder::warn(const std::string& what) {
  warnings_.push_back(where_.str() + ": " + key_ + ": " + what);
}

void SolidBuilder::note(const std::string& what) {
  notes_.push_back(where_.str() + ": " + key_ + ": " + what);
}

void SolidBuilder::open_object() {
  Object object;
  object.name = parts_.empty() ? name_ : name_ + "#" + std::to_string(parts_.size() + 1);
  object.where = where_;
  object.layer = layer_;
  object.first_face = static_cast<std::uint32_t>(env_.faces.size());
  parts_.push_back(static_cast<std::uint32_t>(env_.objects.size()));
  env_.objects.push_back(std::move(object));
  shared_.clear();
}

void SolidBuilder::begin_part() {
  if (env_.objects[parts_.back()].face_count == 0) return;
  open_object();
}

void SolidBuilder::add_face(const std::vector<dvec3>& corners, const FourTones& tones,
                            const std::vector<dvec3>& corner_normals) {
  if (corners.size() < 3) fail("a face needs at least 3 corners");
  if (!corner_normals.empty() && corner_normals.size() != corners.size())
    fail("a face needs one vertex normal per corner");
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
  if (!(twice_area > 1e-12)) fail("degenerate face (zero area)");
  Face face;
  face.normal = n / twice_area;
  face.offset = glm::dot(face.normal, centre);
  for (const dvec3& c : corners) {
    if (std::abs(glm::dot(face.normal, c) - face.offset) > planarity_tolerance)
      fail("face is not planar");
  }
  face.tones = tones;
  const std::uint32_t object = parts_.back();
  face.object = object;
  face.vertices.reserve(corners.size());
  for (const dvec3& c : corners) {
    const auto [it, added] =
        shared_.try_emplace({c.x, c.y, c.z}, static_cast<std::uint32_t>(env_.vertices.size()));
    if (added) env_.vertices.push_back(c);
    face.vertices.push_back(it->second);
  }
  for (const dvec3& m : corner_normals) face.vertex_normals.push_back(glm::normalize(m));
  env_.faces.push_back(std::move(face));
  ++env_.objects[object].face_count;
}

std::vector<std::uint32_t> SolidBuilder::finish() {
  if (parts_.size() > 1 && env_.objects[parts_.back()].face_count == 0) {
    env_.objects.pop_back();
    parts_.pop_back();
  }
  for (std::uint32_t p : parts_) finish_object(env_, p);
  return parts_;
}

void finish_object(Environment& env, std::uint32_t object) {
  Object& obj = env.objects[object];
  std::vector<std::uint32_t> seen;
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
    seen.insert(seen.end(), env.faces[f].vertices.begin(), env.faces[f].vertices.end());
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  bound_object(obj, env.vertices, seen);
}

void bound_object(Object& obj, const std::vector<dvec3>& vertices,
                  const std::vector<std::uint32_t>& corners) {
  dvec3 sum(0.0);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const dvec3& p = vertices[corners[i]];
    if (i == 0) obj.bounds_min = obj.bounds_max = p;
    obj.bounds_min = glm::min(obj.bounds_min, p);
    obj.bounds_max = glm::max(obj.bounds_max, p);
    sum += p;
  }
  obj.centroid = corners.empty() ? dvec3(0.0) : sum / static_cast<double>(corners.size());
}

}  // namespace aeoss
