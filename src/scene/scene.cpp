#include "scene/scene.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <unordered_map>

#include "scene/dem.hpp"
#include "scene/footprints.hpp"
#include "scene/model_book.hpp"
#include "scene/priority.hpp"
#include "scene/solid_builder.hpp"
#include "scene/terrain_levels.hpp"

namespace aeoss {

namespace {

Geodetic read_origin(const TomlTable& t) {
  const Geodetic g = read_geodetic(t, 100000.0);
  t.finish();
  return g;
}

std::filesystem::path beside(const TomlTable& t, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? p : t.file().parent_path() / p;
}

/// Reads a grid named by `key`, rethrowing a missing file at the key's location.
Grid read_grid_key(const TomlTable& terrain, std::string_view key) {
  const std::filesystem::path file = beside(terrain, terrain.string(key));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    terrain.fail(key, "cannot open grid file " + file.string());
  return read_esri_grid(file);
}

/// terrain.size: at most 20 000 km a side, enough for a scene 5 000 km from its origin
/// (tests/cases/far-from-origin); far beyond it (1e20 m) the ground vanished or a frame
/// ran out of memory after the output folder existed.
constexpr Range terrain_extent{0.0, 2.0e7, true};

/// Terrain with levels (`error_px`) is compiled after every object: its faces are
/// the last in the Environment, so that each frame can replace them.
struct PendingLevels {
  std::shared_ptr<TerrainLevels> levels;
  SourceLocation where;
};

std::optional<PendingLevels> add_terrain(Environment& env, CompileReport& report,
                                         const TomlTable& terrain) {
  const FourTones tones = read_tones(terrain.table("tones"));
  if (!terrain.has("grid") && !terrain.has("dem")) {
    const TomlTable size = terrain.table("size");
    const double east = size.number("east", terrain_extent);
    const double north = size.number("north", terrain_extent);
    size.finish();
    terrain.finish();
    SolidBuilder out(env, "terrain", Layer::terrain, terrain.location(), "terrain");
    const double e = east / 2, n = north / 2;
    out.add_face({{-e, -n, 0.0}, {e, -n, 0.0}, {e, n, 0.0}, {-e, n, 0.0}}, tones);
    out.finish();
    return std::nullopt;
  }

  if (terrain.has("grid") && terrain.has("dem"))
    terrain.fail("dem", "give `grid` or `dem`, not both");
  Grid grid;
  if (terrain.has("dem")) {
    DemInfo info;
    grid = read_dem_terrain(terrain, env.origin, &info);  // ENU heights above the origin (dem.hpp)
    report.warnings.insert(report.warnings.end(), info.warnings.begin(), info.warnings.end());
  } else {
    grid = read_grid_key(terrain, "grid");
    const std::string heights = terrain.string_or("heights", "relative");
    if (heights == "ellipsoidal") {
      for (double& h : grid.field.heights) h -= env.origin.height;
    } else if (heights != "relative") {
      terrain.fail("heights", "must be \"relative\" or \"ellipsoidal\"");
    }
  }
  const bool levels = terrain.has("error_px");
  if (levels && terrain.has("tolerance"))
    terrain.fail("tolerance",
                 "the terrain has levels (`error_px`): give `tolerance` or `error_px`");
  const double tolerance = terrain.number_or("tolerance", 0.05, {0.0, 10.0});
  const double error_px = levels ? terrain.number("error_px", {0.0, 100.0, true}) : 0.0;

  TerrainTones tt;
  tt.tones = tones;
  const int cc = grid.field.columns - 1, cr = grid.field.rows - 1;
  if (terrain.has("classes")) {
    const Grid classes = read_grid_key(terrain, "classes");
    const HeightField& c = classes.field;
    if (c.columns != grid.field.columns || c.rows != grid.field.rows || c.west != grid.field.west ||
        c.south != grid.field.south || c.spacing != grid.field.spacing)
      terrain.fail("classes", "the class grid's header must match the height grid's");
    tt.cell_class.resize(static_cast<std::size_t>(cc) * static_cast<std::size_t>(cr));
    for (int j = 0; j < cr; ++j)
      for (int i = 0; i < cc; ++i) {
        const double v = c.heights[static_cast<std::size_t>(j) * c.columns + i];
        if (v != std::floor(v) || std::abs(v) > 1e6)
          terrain.fail("classes", "class values must be whole numbers");
        tt.cell_class[static_cast<std::size_t>(j) * cc + i] = static_cast<int>(v);
      }
    const TomlTable class_tones = terrain.table("class_tones");
    std::vector<int> present(tt.cell_class);
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    for (int v : present) {
      const std::string key = std::to_string(v);
      if (!class_tones.has(key)) continue;  // cells of unlisted classes take `tones`
      tt.classes.push_back(v);
      tt.class_tones.push_back(read_tones(class_tones.table(key)));
    }
    class_tones.finish();
  }
  if (const std::optional<TomlTable> steep = terrain.optional_table("steep")) {
    tt.steep_slope = steep->number("slope", {0.0, 90.0, true});
    tt.steep_tones = read_tones(steep->table("tones"));
    steep->finish();
  }
  for (const TomlTable& band : terrain.tables("bands")) {
    const double above = band.number("above");
    if (!tt.bands.empty() && above <= tt.bands.back().first)
      band.fail("above", "bands must rise in height");
    tt.bands.emplace_back(above, read_tones(band.table("tones")));
    band.finish();
  }
  std::optional<dvec2> surround;  // east, north
  if (const std::optional<TomlTable> size = terrain.optional_table("size")) {
    surround = dvec2(size->number("east", terrain_extent), size->number("north", terrain_extent));
    size->finish();
  }
  if (levels) {
    if (grid.field.columns < 2 || grid.field.rows < 2)
      terrain.fail("error_px", "terrain levels need a grid of at least 2 x 2 points");
    auto built = std::make_shared<TerrainLevels>(build_terrain_levels(grid.field, tt, error_px));
    if (surround) {
      if (!level_edge(grid.field))
        terrain.fail("size",
                     "a surround of terrain with levels (`error_px`) needs a level grid "
                     "edge");
      // Whether the surround contains the grid, asked now rather than in the first frame.
      std::vector<TerrainFace> none;
      std::string why;
      if (!add_surround(grid.field, surround->x, surround->y, tones, none, why))
        terrain.fail("size", why);
      built->surround = surround;
      built->surround_tones = tones;
    }
    terrain.finish();
    report.has_grid = true;
    report.terrain.cells = (grid.field.columns - 1) * (grid.field.rows - 1);
    report.terrain.unmerged_faces = 2 * report.terrain.cells;
    env.terrain = std::move(grid.field);
    return PendingLevels{std::move(built), terrain.location()};
  }
  std::vector<TerrainFace> faces =
      terrain_faces(grid.field, tt, tolerance, surround && level_edge(grid.field), report.terrain);
  if (std::string why;
      surround && !add_surround(grid.field, surround->x, surround->y, tones, faces, why))
    terrain.fail("size", why);
  terrain.finish();
  report.has_grid = true;
  append_terrain_objects(env, std::move(faces), terrain.location());
  env.terrain = std::move(grid.field);
  return std::nullopt;
}

/// The names of `env.objects`, kept up to date as objects are added: each name is
/// looked up once, so checking n objects costs O(n), not O(n²).
struct ObjectNames {
  std::unordered_map<std::string, std::size_t> index;
  std::size_t seen = 0;
  const Object* find(const Environment& env, const std::string& name) {
    for (; seen < env.objects.size(); ++seen) index.emplace(env.objects[seen].name, seen);
    const auto it = index.find(name);
    return it == index.end() ? nullptr : &env.objects[it->second];
  }
};
/// The ground-truth class of a model page (an object's `class` key overrides it).
std::string_view model_class(std::string_view model) {
  if (model.ends_with("building")) return "building";
  if (model == "lattice_tower") return "tower";
  if (model == "missile_launcher") return "missile";
  if (model == "polyhedron" || model == "prism") return "structure";
  return model;  // tank, dome, pad, road, sign, letter
}

void add_object(Environment& env, CompileReport& report, const GeographicLib::LocalCartesian& enu,
                const TomlTable& object, ObjectNames& names) {
  const std::string model = object.string("model");
  const ModelPage* page = find_model(model);
  if (!page) object.fail("model", "unknown model \"" + model + "\"");
  const std::string name = object.string("name");
  if (name.empty() || name.find('#') != std::string::npos)
    object.fail("name", "must be a non-empty name without '#'");
  if (const Object* other = names.find(env, name))
    object.fail("name", "object name \"" + name + "\" is already used at " + other->where.str());

  const TomlTable at = object.table("at");
  Placement place;
  if (at.has("lat") || at.has("lon")) {
    const double lat = at.number("lat", {-90.0, 90.0});
    const double lon = at.number("lon", {-180.0, 180.0});
    double z = 0.0;
    enu.Forward(lat, lon, env.origin.height, place.at.x, place.at.y, z);
    if (std::hypot(place.at.x, place.at.y) > 200000.0)
      at.fail("lat", "is more than 200 km from the scene's origin");
  } else {
    place.at.x = at.number("east", object_reach);
    place.at.y = at.number("north", object_reach);
  }
  at.finish();
  place.heading = object.number_or("heading", 0.0, {-360.0, 360.0});
  const double height = object.number_or("height", 0.0, {-1000.0, 100000.0});
  place.terrain = &env.terrain;
  place.at.z = env.terrain.height_at(place.at.x, place.at.y) + height;

  const std::string category = object.string_or("class", std::string(model_class(model)));
  if (category.empty()) object.fail("class", "must be a non-empty class name");

  const std::size_t faces_before = env.faces.size(), objects_before = env.objects.size();
  SolidBuilder out(env, name, page->layer, object.location(), object.path(""));
  page->build(object, place, out);
  object.finish();
  for (std::size_t i = objects_before; i < env.objects.size(); ++i)
    env.objects[i].category = category;
  if (env.faces.size() == faces_before) out.fail("the model produced no faces");
  out.finish();
  report.notes.insert(report.notes.end(), out.notes().begin(), out.notes().end());
  report.warnings.insert(report.warnings.end(), out.warnings().begin(), out.warnings().end());
}

}  // namespace

CompiledScene compile_scene_report(const TomlTable& root) {
  CompiledScene result;
  Environment& env = result.env;
  CompileReport& report = result.report;
  const TomlTable scene = root.table("scene");
  env.name = scene.string("name");
  if (env.name.empty() || env.name.find_first_of("/\\") != std::string::npos)
    scene.fail("name", "must be a non-empty name without slashes");
  env.origin = read_origin(scene.table("origin"));
  scene.finish();
  const GeographicLib::LocalCartesian enu(env.origin.lat, env.origin.lon, env.origin.height);

  const std::optional<PendingLevels> levels = add_terrain(env, report, root.table("terrain"));
  const std::vector<TomlTable> objects = root.tables("object");
  ObjectNames names;
  for (const TomlTable& object : objects) add_object(env, report, enu, object, names);
  for (const TomlTable& buildings : root.tables("buildings")) {  // footprints.hpp
    const FootprintReport added = add_footprints(env, buildings);
    report.notes.push_back(buildings.location("source").str() + ": " +
                           std::to_string(added.buildings) + " buildings (" +
                           std::to_string(added.parts) + " convex parts) and " +
                           std::to_string(added.roads) + " roads from footprints, " +
                           std::to_string(added.skipped) + " features skipped");
    report.notes.insert(report.notes.end(), added.notes.begin(), added.notes.end());
    report.warnings.insert(report.warnings.end(), added.warnings.begin(), added.warnings.end());
  }
  root.finish();
  report.scene_objects = static_cast<int>(objects.size());
  if (levels)
    report.terrain.faces =
        static_cast<int>(append_terrain_levels(env, levels->levels, levels->where));

  build_priority(env);
  report.priority_nodes = static_cast<int>(env.priority.size());
  for (const PriorityNode& node : env.priority)
    (node.is_leaf() ? report.leaves : report.separating_planes) += 1;
  for (const UnseparatedPair& pair : env.unseparated) {
    const Object& a = env.objects[env.clusters[pair.a].objects.front()];
    const Object& b = env.objects[env.clusters[pair.b].objects.front()];
    report.warnings.push_back(a.where.str() + ": object \"" + a.name + "\" interpenetrates \"" +
                              b.name + "\" (" + b.where.str() +
                              "): no plane separates them; they render, ordered by distance");
  }
  for (const auto& [ia, ib] : overlapping_decals(env)) {
    const Object &a = env.objects[ia], &b = env.objects[ib];
    report.warnings.push_back(a.where.str() + ": decal \"" + a.name + "\" overlaps decal \"" +
                              b.name + "\" (" + b.where.str() +
                              "): which is on top depends on the view");
  }
  return result;
}

CompiledScene compile_scene_report(const std::filesystem::path& file) {
  return compile_scene_report(read_toml_file(file));
}

Environment compile_scene(const TomlTable& root) { return compile_scene_report(root).env; }

Environment compile_scene(const std::filesystem::path& file) {
  return compile_scene_report(file).env;
}

}  // namespace aeoss
