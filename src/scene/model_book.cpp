#include "scene/model_book.hpp"

#include <cmath>

namespace aeoss {

// One line per page of the model book.
ModelPage box_building_page();
ModelPage gable_roof_building_page();
ModelPage hip_roof_building_page();
ModelPage tank_page();
ModelPage dome_page();
ModelPage pad_page();
ModelPage road_page();
ModelPage sign_page();
ModelPage lattice_tower_page();
ModelPage missile_launcher_page();
ModelPage letter_page();
ModelPage prism_page();
ModelPage polyhedron_page();
ModelPage mesh_page();

const std::vector<ModelPage>& model_book() {
  static const std::vector<ModelPage> pages = {
      box_building_page(),
      gable_roof_building_page(),
      hip_roof_building_page(),
      tank_page(),
      dome_page(),
      pad_page(),
      road_page(),
      sign_page(),
      lattice_tower_page(),
      missile_launcher_page(),
      letter_page(),
      prism_page(),
      polyhedron_page(),
      mesh_page(),
  };
  return pages;
}

const ModelPage* find_model(std::string_view name) {
  for (const ModelPage& page : model_book())
    if (page.name == name) return &page;
  return nullptr;
}

dvec3 Placement::direction(const dvec3& local) const {
  const double h = heading * degrees;
  const dvec3 forward(std::sin(h), std::cos(h), 0.0);  // local x
  const dvec3 left(-std::cos(h), std::sin(h), 0.0);    // local y
  return local.x * forward + local.y * left + dvec3(0.0, 0.0, local.z);
}

dvec3 Placement::to_enu(const dvec3& local) const { return at + direction(local); }

double Placement::ground(const dvec3& enu) const {
  return terrain ? terrain->height_at(enu.x, enu.y) : 0.0;
}

FourTones read_tones(const TomlTable& t) {
  const Range tone{0.0, 255.0};
  FourTones tones;
  tones.day_bright = static_cast<float>(t.number("day_bright", tone));
  tones.day_dark = static_cast<float>(t.number("day_dark", tone));
  tones.night_bright = static_cast<float>(t.number("night_bright", tone));
  tones.night_dark = static_cast<float>(t.number("night_dark", tone));
  t.finish();
  return tones;
}

FourTones read_tone_group(const TomlTable& object, std::string_view group) {
  const TomlTable tones = object.table("tones");
  const FourTones out = read_tones(tones.table(group));
  return out;
}

FourTones read_tone_group_or(const TomlTable& object, std::string_view group,
                             const FourTones& fallback) {
  const std::optional<TomlTable> tones = object.optional_table("tones");
  if (!tones || !tones->has(group)) return fallback;
  return read_tones(tones->table(group));
}

void finish_tones(const TomlTable& object) {
  if (const std::optional<TomlTable> tones = object.optional_table("tones")) tones->finish();
}

}  // namespace aeoss
