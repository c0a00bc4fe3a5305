#include "flight/sensor_reader.hpp"

#include "sensor/sensor.hpp"

namespace aeoss {

SensorSettings read_sensor_settings(const TomlTable& t) {
  SensorSettings s;
  const std::string preset = t.string("preset");
  if (!sensor_preset(preset, s)) {
    std::string names;
    for (auto n : sensor_preset_names()) names += (names.empty() ? "" : ", ") + std::string(n);
    t.fail("preset", "unknown sensor preset \"" + preset + "\" (known: " + names + ")");
  }
  s.noise_percent = t.number_or("noise", s.noise_percent, non_negative);
  s.gain = t.number_or("gain", s.gain);
  s.brightness = t.number_or("brightness", s.brightness);
  s.bits = static_cast<int>(t.integer_or("bits", s.bits, {1.0, 16.0}));
  if (auto k = t.optional_table("kernel")) {
    s.kernel_width = static_cast<int>(k->integer("width", {1.0, 99.0}));
    s.kernel_height = static_cast<int>(k->integer("height", {1.0, 99.0}));
    if (s.kernel_width % 2 == 0) k->fail("width", "kernel width must be odd");
    if (s.kernel_height % 2 == 0) k->fail("height", "kernel height must be odd");
    s.kernel = k->number_array("weights");
    k->finish();
  }
  if (t.has("sensitivity")) {
    s.line_gains.clear();
    for (double percent : t.number_array("sensitivity", non_negative))
      s.line_gains.push_back(percent / 100.0);
    if (s.line_gains.empty()) t.fail("sensitivity", "needs at least one gain");
  }
  if (const std::string problem = validate(s); !problem.empty()) t.fail("", problem);
  t.finish();
  return s;
}

SensorSchedule read_sensor_schedule(const TomlTable& root) {
  return {read_sensor_settings(root.table("sensor"))};
}

SensorSettings sensor_at(const SensorSchedule& schedule, double /*time*/) { return schedule.base; }

}  // namespace aeoss
