#include "app/compile.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "scene/terrain_levels.hpp"

namespace aeoss {

void setup_compile(CLI::App& app, CompileOptions& o) {
  auto* cmd = app.add_subcommand("compile", "validate an environment and print its summary");
  cmd->add_option("scene", o.scene, "scene file (terrain/<scene>/scene.toml)")->required();
  cmd->add_flag("--json", o.json, "print the summary as JSON");
}

std::string compile_summary(const CompiledScene& scene, bool json) {
  const Environment& env = scene.env;
  const CompileReport& r = scene.report;
  int by_layer[3] = {0, 0, 0};
  int faces_by_layer[3] = {0, 0, 0};
  int curved = 0;
  for (const Object& o : env.objects) {
    ++by_layer[static_cast<int>(o.layer)];
    faces_by_layer[static_cast<int>(o.layer)] += static_cast<int>(o.face_count);
  }
  for (const Face& f : env.faces) curved += !f.vertex_normals.empty();
  nlohmann::json j;
  j["scene"] = env.name;
  j["origin"] = {{"lat", env.origin.lat}, {"lon", env.origin.lon}, {"height", env.origin.height}};
  j["scene_objects"] = r.scene_objects;
  j["objects"] = env.objects.size();
  j["objects_by_layer"] = {
      {"solid", by_layer[0]}, {"decal", by_layer[1]}, {"terrain", by_layer[2]}};
  j["faces"] = env.faces.size();
  j["faces_by_layer"] = {
      {"solid", faces_by_layer[0]}, {"decal", faces_by_layer[1]}, {"terrain", faces_by_layer[2]}};
  j["curved_faces"] = curved;
  j["vertices"] = env.vertices.size();
  j["clusters"] = env.clusters.size();
  j["priority"] = {{"nodes", r.priority_nodes},
                   {"separating_planes", r.separating_planes},
                   {"leaves", r.leaves},
                   {"unseparated_pairs", env.unseparated.size()}};
  if (r.has_grid) {
    const TerrainStats& t = r.terrain;
    j["terrain"] = {
        {"cells", t.cells},
        {"unmerged_faces", t.unmerged_faces},
        {"faces", t.faces},
        {"regions", t.regions},
        {"reduction", t.faces > 0 ? static_cast<double>(t.unmerged_faces) / t.faces : 0.0},
        {"tolerance", t.tolerance},
        {"largest_shift", t.largest_shift}};
    if (env.levels)
      j["terrain"]["levels"] = {{"error_px", env.levels->error_px},
                                {"tiles", env.levels->tiles()},
                                {"coarsest_faces", t.faces}};
  }
  j["notes"] = r.notes;
  j["warnings"] = r.warnings;
  if (json) return j.dump(2) + "\n";

  std::string s = fmt::format("scene {} at lat {:.6f} lon {:.6f} height {:.1f} m\n", env.name,
                              env.origin.lat, env.origin.lon, env.origin.height);
  s += fmt::format("  objects   {} from {} scene entries ({} solid, {} decal, {} terrain)\n",
                   env.objects.size(), r.scene_objects, by_layer[0], by_layer[1], by_layer[2]);
  s += fmt::format("  faces     {} ({} solid, {} decal, {} terrain; {} with vertex normals)\n",
                   env.faces.size(), faces_by_layer[0], faces_by_layer[1], faces_by_layer[2],
                   curved);
  s += fmt::format("  vertices  {}\n", env.vertices.size());
  s += fmt::format(
      "  clusters  {}; priority tree {} nodes: {} separating planes, {} leaves; {} unseparated "
      "pairs\n",
      env.clusters.size(), r.priority_nodes, r.separating_planes, r.leaves, env.unseparated.size());
  if (r.has_grid && env.levels) {
    s += fmt::format(
        "  terrain   {} cells in {} tiles with levels of detail (error_px {}): {} faces at the "
        "coarsest levels; each frame draws its own\n",
        r.terrain.cells, env.levels->tiles(), env.levels->error_px, r.terrain.faces);
  } else if (r.has_grid) {
    const TerrainStats& t = r.terrain;
    s += fmt::format(
        "  terrain   {} cells: {} faces instead of {} ({:.1f}x fewer) in {} planar regions; "
        "tolerance {} m, largest vertex shift {:.4f} m\n",
        t.cells, t.faces, t.unmerged_faces,
        t.faces > 0 ? static_cast<double>(t.unmerged_faces) / t.faces : 0.0, t.regions, t.tolerance,
        t.largest_shift);
  }
  for (const std::string& n : r.notes) s += "  changed: " + n + "\n";
  for (const std::string& w : r.warnings) s += "  warning: " + w + "\n";
  return s;
}

std::string run_compile(const CompileOptions& o) {
  const CompiledScene scene = compile_scene_report(o.scene);
  const std::string text = compile_summary(scene, o.json);
  std::fputs(text.c_str(), stdout);
  return text;
}

}  // namespace aeoss
