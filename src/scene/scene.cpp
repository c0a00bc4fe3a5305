#include "scene/scene.hpp"

#include "scene/model_book.hpp"
#include "scene/solid_builder.hpp"

namespace aeoss {

namespace {

Geodetic read_origin(const TomlTable& t) {
  Geodetic g;
  g.lat = t.number("lat", {-90.0, 90.0});
  g.lon = t.number("lon", {-180.0, 180.0});
  g.height = t.number("height", {-12000.0, 100000.0});
  t.finish();
  return g;
}

/// The flat ground: one square face at the origin's height, layer terrain.
void add_flat_terrain(Environment& env, const TomlTable& terrain) {
  const TomlTable size = terrain.table("size");
  const double east = size.number("east", positive);
  const double north = size.number("north", positive);
  size.finish();
  const FourTones tones = read_tones(terrain.table("tones"));
  terrain.finish();

  const auto id = static_cast<std::uint32_t>(env.objects.size());
  env.objects.push_back({"terrain", terrain.location(), Layer::terrain});
  SolidBuilder out(env, id, terrain.location(), "terrain");
  const double e = east / 2, n = north / 2;
  out.add_face({{-e, -n, 0.0}, {e, -n, 0.0}, {e, n, 0.0}, {-e, n, 0.0}}, tones);
  finish_object(env, id);
}

void add_object(Environment& env, const TomlTable& object) {
  const std::string model = object.string("model");
  const ModelPage* page = find_model(model);
  if (!page) object.fail("model", "unknown model \"" + model + "\"");
  const std::string name = object.string("name");
  for (const Object& other : env.objects)
    if (other.name == name)
      object.fail("name", "object name \"" + name + "\" is already used at " + other.where.str());

  const TomlTable at = object.table("at");
  Placement place;
  place.at = {at.number("east"), at.number("north"), 0.0};
  at.finish();
  place.heading = object.number_or("heading", 0.0, {-360.0, 360.0});

  const auto id = static_cast<std::uint32_t>(env.objects.size());
  env.objects.push_back({name, object.location(), page->layer});
  SolidBuilder out(env, id, object.location(), object.path(""));
  page->build(object, place, out);
  object.finish();
  finish_object(env, id);
}

}  // namespace

Environment compile_scene(const TomlTable& root) {
  Environment env;
  const TomlTable scene = root.table("scene");
  env.name = scene.string("name");
  if (env.name.empty() || env.name.find_first_of("/\\") != std::string::npos)
    scene.fail("name", "must be a non-empty name without slashes");
  env.origin = read_origin(scene.table("origin"));
  scene.finish();

  add_flat_terrain(env, root.table("terrain"));
  for (const TomlTable& object : root.tables("object")) add_object(env, object);
  root.finish();
  return env;
}

Environment compile_scene(const std::filesystem::path& file) {
  return compile_scene(read_toml_file(file));
}

}  // namespace aeoss
