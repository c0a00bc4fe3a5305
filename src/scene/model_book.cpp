#include "scene/model_book.hpp"

#include <cmath>

namespace aeoss {

// One line per page of the model book.
ModelPage box_building_page();
ModelPage pad_page();

const std::vector<ModelPage>& model_book() {
  static const std::vector<ModelPage> pages = {
      box_building_page(),
      pad_page(),
  };
  return pages;
}

const ModelPage* find_model(std::string_view name) {
  for (const ModelPage& page : model_book())
    if (page.name == name) return &page;
  return nullptr;
}

dvec3 Placement::to_enu(const dvec3& local) const {
  const double h = heading * degrees;
  const dvec3 forward(std::sin(h), std::cos(h), 0.0);  // local x
  const dvec3 left(-std::cos(h), std::sin(h), 0.0);    // local y
  return at + local.x * forward + local.y * left + dvec3(0.0, 0.0, local.z);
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

}  // namespace aeoss
