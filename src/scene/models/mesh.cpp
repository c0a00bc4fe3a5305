/// Model book page `mesh`: a 3D model from a file (glTF 2.0 `.gltf`/`.glb`, Wavefront
/// `.obj` with its `.mtl`, and the other formats Assimp reads).
///
///     file  = "hangar.gltf"   # path relative to the scene file
///     scale = 1.0             # file units to metres (default 1), > 0
///     pitch = 0.0             # degrees, nose (local x) up (default 0), -90..90
///     roll  = 0.0             # degrees, right side down (default 0), -180..180
///     tones.<material> = { ... }  # per material name in the file (default 180/120/100/90);
///                             # a group naming no material of the file is an error
///
/// Axes: the file is read as glTF defines it (and as OBJ files are usually written):
/// +y up, +x to the right, +z toward the viewer. At heading 0 the file's +x points east
/// and its -z north; `roll`, then `pitch`, then the object's `heading` turn it about its
/// local origin, which sits at `at` (on the terrain plus `height`). Node transforms are
/// applied; faces are triangulated.
///
/// Priority. A mesh that is closed (every edge shared by two triangles, in opposite
/// directions) and convex (every vertex on or behind every triangle's plane, within
/// 1e-6 of its size) is one solid; its coplanar triangles of one material become one
/// convex face. Any other mesh is cut into convex patches: triangles grown across shared
/// edges while every triangle of the patch stays on or behind every other's plane. Each
/// patch is a part of its own (a convex surface never hides itself from any viewpoint),
/// so the priority tree orders the patches by their planes, and a set of patches no plane
/// separates is resolved by depth as interpenetrating solids are. The split is reported.
/// A mesh that is not closed also warns: its faces are one-sided, so it shows holes
/// where its back faces would be seen.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <map>
#include <set>

#include "scene/shapes.hpp"

namespace aeoss {

namespace {

struct Triangle {
  std::uint32_t v[3];
  std::uint32_t material;
  dvec3 normal;
  double offset;
};

/// 2D convex hull (counter-clockwise), Andrew's monotone chain; collinear points dropped.
std::vector<std::size_t> hull(const std::vector<dvec2>& p) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return p[a].x < p[b].x || (p[a].x == p[b].x && p[a].y < p[b].y);
  });
  auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {
    return (p[a].x - p[o].x) * (p[b].y - p[o].y) - (p[a].y - p[o].y) * (p[b].x - p[o].x);
  };
  std::vector<std::size_t> h(2 * idx.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], idx[i]) <= 1e-12) --k;
    h[k++] = idx[i];
  }
  for (std::size_t i = idx.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], idx[i]) <= 1e-12) --k;
    h[k++] = idx[i];
  }
  h.resize(k > 0 ? k - 1 : 0);
  return h;
}

}  // namespace

ModelPage mesh_page() {
  return {
      "mesh",
      "3D model from a glTF 2.0 / GLB or OBJ file (non-convex meshes cut into convex patches)",
      Layer::solid, [](const TomlTable& object, const Placement& place, SolidBuilder& out) {
        const std::filesystem::path given(object.string("file"));
        const std::filesystem::path file =
            given.is_absolute() ? given : object.file().parent_path() / given;
        const double scale = object.number_or("scale", 1.0, positive);
        const double pitch = object.number_or("pitch", 0.0, {-90.0, 90.0});
        const double roll = object.number_or("roll", 0.0, {-180.0, 180.0});
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec))
          object.fail("file", "cannot open mesh file " + file.string());
        Assimp::Importer importer;
        const aiScene* scene = importer.ReadFile(
            file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                               aiProcess_PreTransformVertices | aiProcess_FindDegenerates |
                               aiProcess_SortByPType);
        if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
          object.fail("file",
                      file.string() + ": cannot read the mesh: " + importer.GetErrorString());

        // File axes to the object's local frame (x forward = the file's -z, y left = -x,
        // z up = y), then roll about x, pitch (nose up) about y.
        const double cr = std::cos(roll * degrees), sr = std::sin(roll * degrees);
        const double cp = std::cos(pitch * degrees), sp = std::sin(pitch * degrees);
        auto local = [&](const aiVector3D& v) {
          dvec3 p(-v.z * scale, -v.x * scale, v.y * scale);
          p = dvec3(p.x, cr * p.y - sr * p.z, sr * p.y + cr * p.z);     // roll: left side up
          return dvec3(cp * p.x - sp * p.z, p.y, sp * p.x + cp * p.z);  // pitch: nose up
        };
        std::vector<dvec3> vertices;
        std::map<std::tuple<double, double, double>, std::uint32_t> shared;
        std::vector<std::string> materials;
        std::vector<Triangle> triangles;
        for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
          const aiMesh* mesh = scene->mMeshes[m];
          if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
          const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
          aiString material_name;
          material->Get(AI_MATKEY_NAME, material_name);
          std::string mname = material_name.length ? material_name.C_Str() : "default";
          auto it = std::find(materials.begin(), materials.end(), mname);
          const auto mi = static_cast<std::uint32_t>(it - materials.begin());
          if (it == materials.end()) materials.push_back(mname);
          std::vector<std::uint32_t> ids(mesh->mNumVertices);
          for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
            const dvec3 p = local(mesh->mVertices[i]);
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
              const aiVector3D& v = mesh->mVertices[i];
              object.fail("file", file.string() + ": a vertex of mesh '" + mesh->mName.C_Str() +
                                      "' is not a finite number once scaled (" +
                                      std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                                      std::to_string(v.z) + ")");
            }
            const auto key = std::make_tuple(p.x, p.y, p.z);
            const auto [pos, added] =
                shared.emplace(key, static_cast<std::uint32_t>(vertices.size()));
            if (added) vertices.push_back(p);
            ids[i] = pos->second;
          }
          for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices != 3) continue;
            Triangle t{{ids[face.mIndices[0]], ids[face.mIndices[1]], ids[face.mIndices[2]]},
                       mi,
                       dvec3(0.0),
                       0.0};
            const dvec3 n = glm::cross(vertices[t.v[1]] - vertices[t.v[0]],
                                       vertices[t.v[2]] - vertices[t.v[0]]);
            // Degenerate (or so large that its normal overflows): no face.
            if (const double length = glm::length(n); !(length >= 1e-12) || !std::isfinite(length))
              continue;
            t.normal = glm::normalize(n);
            t.offset = glm::dot(t.normal, vertices[t.v[0]]);
            triangles.push_back(t);
          }
        }
        if (triangles.empty()) object.fail("file", file.string() + ": the mesh has no triangles");

        std::vector<FourTones> tones;
        for (const std::string& mname : materials)
          tones.push_back(read_tone_group_or(object, mname, {180, 120, 100, 90}));
        finish_tones(object);

        dvec3 lo(1e300), hi(-1e300);
        for (const dvec3& v : vertices) {
          lo = glm::min(lo, v);
          hi = glm::max(hi, v);
        }
        const double tolerance = 1e-6 * std::max(1.0, glm::length(hi - lo));
        // Closed: every directed edge once, and its reverse once.
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
        for (const Triangle& t : triangles)
          for (int k = 0; k < 3; ++k) ++edges[{t.v[k], t.v[(k + 1) % 3]}];
        bool closed = true;
        for (const auto& [e, count] : edges) {
          const auto rev = edges.find({e.second, e.first});
          if (count != 1 || rev == edges.end() || rev->second != 1) closed = false;
        }
        auto behind = [&](const Triangle& plane, const Triangle& t) {
          for (std::uint32_t v : t.v)
            if (glm::dot(plane.normal, vertices[v]) - plane.offset > tolerance) return false;
          return true;
        };
        bool convex = closed;
        for (std::size_t a = 0; a < triangles.size() && convex; ++a)
          for (const dvec3& v : vertices)
            if (glm::dot(triangles[a].normal, v) - triangles[a].offset > tolerance) {
              convex = false;
              break;
            }
        auto enu = [&](std::uint32_t v) { return place.to_enu(vertices[v]); };

        if (convex) {
          // One solid: the triangles on one plane of one material as one convex face.
          std::vector<bool> used(triangles.size(), false);
          for (std::size_t a = 0; a < triangles.size(); ++a) {
            if (used[a]) continue;
            std::vector<std::uint32_t> corners;
            for (std::size_t b = a; b < triangles.size(); ++b)
              if (!used[b] && triangles[b].material == triangles[a].material &&
                  glm::dot(triangles[b].normal, triangles[a].normal) > 1 - 1e-9 &&
                  std::abs(triangles[b].offset - triangles[a].offset) < tolerance) {
                used[b] = true;
                corners.insert(corners.end(), triangles[b].v, triangles[b].v + 3);
              }
            std::sort(corners.begin(), corners.end());
            corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
            const dvec3 n = triangles[a].normal;
            const dvec3 e1 = glm::normalize(std::abs(n.x) < 0.9 ? glm::cross(n, dvec3(1, 0, 0))
                                                                : glm::cross(n, dvec3(0, 1, 0)));
            const dvec3 e2 = glm::cross(n, e1);
            std::vector<dvec2> flat;
            for (std::uint32_t v : corners)
              flat.emplace_back(glm::dot(vertices[v], e1), glm::dot(vertices[v], e2));
            std::vector<dvec3> face;
            for (std::size_t k : hull(flat)) face.push_back(enu(corners[k]));
            out.add_face(face, tones[triangles[a].material]);
          }
          return;
        }

        // Convex patches grown across shared edges.
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> by_edge;
        for (std::size_t a = 0; a < triangles.size(); ++a)
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = triangles[a].v[k], w = triangles[a].v[(k + 1) % 3];
            by_edge[{std::min(u, w), std::max(u, w)}].push_back(a);
          }
        std::vector<int> patch(triangles.size(), -1);
        int patches = 0;
        for (std::size_t seed = 0; seed < triangles.size(); ++seed) {
          if (patch[seed] >= 0) continue;
          std::vector<std::size_t> members{seed}, queue{seed};
          patch[seed] = patches;
          while (!queue.empty()) {
            const std::size_t a = queue.back();
            queue.pop_back();
            for (int k = 0; k < 3; ++k) {
              const std::uint32_t u = triangles[a].v[k], w = triangles[a].v[(k + 1) % 3];
              for (std::size_t b : by_edge[{std::min(u, w), std::max(u, w)}]) {
                if (patch[b] >= 0) continue;
                bool fits = true;
                for (std::size_t m : members)
                  if (!behind(triangles[m], triangles[b]) || !behind(triangles[b], triangles[m])) {
                    fits = false;
                    break;
                  }
                if (!fits) continue;
                patch[b] = patches;
                members.push_back(b);
                queue.push_back(b);
              }
            }
          }
          for (std::size_t m : members) {
            const Triangle& t = triangles[m];
            out.add_face({enu(t.v[0]), enu(t.v[1]), enu(t.v[2])}, tones[t.material]);
          }
          out.begin_part();
          ++patches;
        }
        out.note("non-convex mesh " + given.string() + " cut into " + std::to_string(patches) +
                 " convex patches");
        if (!closed)
          out.warn("mesh " + given.string() +
                   " is not closed: its faces are one-sided, and it shows holes where its back "
                   "faces would be seen");
      }};
}

}  // namespace aeoss
