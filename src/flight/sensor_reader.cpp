#include "flight/sensor_reader.hpp"

#include <algorithm>

#include "sensor/sensor.hpp"

namespace aeoss {

namespace {

template <class Enum>
Enum read_choice(const TomlTable& t, std::string_view key, Enum fallback) {
  if (!t.has(key)) return (t.string_or(key, ""), fallback);
  const std::string text = t.string(key);
  if (const std::optional<Enum> value = value_named<Enum>(text)) return *value;
  t.fail(key, "\"" + text + "\" is not one of " + known_names<Enum>());
}

void read_kernel(const TomlTable& k, TransferFunction& tf) {
  const int forms = int{k.has("weights")} + int{k.has("gaussian")} + int{k.has("uniform")};
  if (forms != 1)
    k.fail("",
           "a kernel is one of { width, height, weights }, { gaussian = [across, down] } or { "
           "uniform = [width, height] }");
  constexpr Range side{1.0, static_cast<double>(max_kernel_side)};
  TransferFunction t;
  if (k.has("weights")) {
    t.kind = KernelKind::weights;
    t.width = static_cast<int>(k.integer("width", side));
    t.height = static_cast<int>(k.integer("height", side));
    t.weights = k.number_array("weights");
  } else if (k.has("gaussian")) {
    t.kind = KernelKind::gaussian;
    const std::vector<double> size = k.number_array("gaussian", positive);
    if (size.size() != 2)
      k.fail("gaussian", "expected [across, down] arcminutes of significant return");
    t.gaussian_width_arcmin = size[0];
    t.gaussian_height_arcmin = size[1];
  } else {
    t.kind = KernelKind::uniform;
    const std::vector<double> size = k.number_array("uniform", side);
    if (size.size() != 2) k.fail("uniform", "expected [width, height] in elements");
    for (double v : size)
      if (v != std::floor(v)) k.fail("uniform", "width and height must be whole elements");
    t.width = static_cast<int>(size[0]);
    t.height = static_cast<int>(size[1]);
  }
  k.finish();
  // The kernel's rules (odd sides, the weights' count and sum) are `kernel_problem`'s.
  if (const std::optional<KernelProblem> problem = kernel_problem(t, {}))
    k.fail(problem->key, problem->message);
  tf = t;
}

std::vector<double> read_gains(const TomlTable& t, std::string_view key) {
  std::vector<double> gains;
  for (double percent : t.number_array(key, non_negative)) gains.push_back(percent / 100.0);
  if (gains.empty()) t.fail(key, "needs at least one gain");
  return gains;
}

void check(const TomlTable& t, const SensorSettings& s) {
  if (const std::string problem = validate(s); !problem.empty()) t.fail("", problem);
}

double lerp(double a, double b, double f) { return a + (b - a) * f; }

}  // namespace

void apply_sensor_table(const TomlTable& t, SensorSettings& s) {
  if (auto k = t.optional_table("kernel")) read_kernel(*k, s.transfer);
  if (t.has("sensitivity")) s.line_gains = read_gains(t, "sensitivity");
  if (t.has("column_sensitivity")) s.column_gains = read_gains(t, "column_sensitivity");
  s.noise_percent = t.number_or("noise", s.noise_percent, non_negative);
  s.noise_model = read_choice(t, "noise_model", s.noise_model);
  s.noise_shape = read_choice(t, "noise_shape", s.noise_shape);
  s.gain = t.number_or("gain", s.gain);
  s.brightness = t.number_or("brightness", s.brightness);
  s.auto_gain.enabled = t.boolean_or("auto_gain", s.auto_gain.enabled);
  s.auto_gain.window =
      static_cast<int>(t.integer_or("auto_gain_window", s.auto_gain.window, {1.0, 100000.0}));
  if (t.has("auto_gain_percentiles")) {
    const std::vector<double> p = t.number_array("auto_gain_percentiles", {0.0, 100.0});
    if (p.size() != 2 || !(p[0] < p[1]))
      t.fail("auto_gain_percentiles", "expected [low, high] with low < high");
    s.auto_gain.low_percent = p[0];
    s.auto_gain.high_percent = p[1];
  }
  s.polarity = read_choice(t, "polarity", s.polarity);
  s.bits = static_cast<int>(t.integer_or("bits", s.bits, {1.0, 16.0}));
}

namespace {
SensorSettings read_base(const TomlTable& t) {
  SensorSettings s;
  const std::string preset = t.string("preset");
  if (!sensor_preset(preset, s))
    t.fail("preset",
           "unknown sensor preset \"" + preset + "\" (known: " + known_preset_names() + ")");
  apply_sensor_table(t, s);
  check(t, s);
  return s;
}
}  // namespace

SensorSettings read_sensor_settings(const TomlTable& t) {
  SensorSettings s = read_base(t);
  t.finish();
  return s;
}

SensorSchedule read_sensor_schedule(const TomlTable& root) {
  const TomlTable t = root.table("sensor");
  SensorSchedule schedule{read_base(t), {}};
  const SensorSettings* before = &schedule.base;
  double last = 0.0;
  for (const TomlTable& k : t.tables("key")) {
    SensorKey key{k.number("time", positive), *before};
    if (key.time <= last)
      k.fail("time", "key times must increase (and be after 0, the table's own time)");
    if (k.has("preset"))
      k.fail("preset", "a key changes settings; the preset is chosen once, in [sensor]");
    apply_sensor_table(k, key.settings);
    check(k, key.settings);
    k.finish();
    last = key.time;
    schedule.keys.push_back(std::move(key));
    before = &schedule.keys.back().settings;
  }
  t.finish();
  return schedule;
}

SensorSettings sensor_at(const SensorSchedule& schedule, double time) {
  const auto& keys = schedule.keys;
  if (keys.empty() || time <= 0.0) return schedule.base;
  if (time >= keys.back().time) return keys.back().settings;
  const auto next = std::upper_bound(keys.begin(), keys.end(), time,
                                     [](double t, const SensorKey& k) { return t < k.time; });
  const double t0 = next == keys.begin() ? 0.0 : std::prev(next)->time;
  const SensorSettings& a = next == keys.begin() ? schedule.base : std::prev(next)->settings;
  const SensorSettings& b = next->settings;
  const double f = (time - t0) / (next->time - t0);
  SensorSettings s = a;
  s.noise_percent = lerp(a.noise_percent, b.noise_percent, f);
  s.gain = lerp(a.gain, b.gain, f);
  s.brightness = lerp(a.brightness, b.brightness, f);
  s.auto_gain.low_percent = lerp(a.auto_gain.low_percent, b.auto_gain.low_percent, f);
  s.auto_gain.high_percent = lerp(a.auto_gain.high_percent, b.auto_gain.high_percent, f);
  if (a.transfer.kind == KernelKind::gaussian && b.transfer.kind == KernelKind::gaussian) {
    s.transfer.gaussian_width_arcmin =
        lerp(a.transfer.gaussian_width_arcmin, b.transfer.gaussian_width_arcmin, f);
    s.transfer.gaussian_height_arcmin =
        lerp(a.transfer.gaussian_height_arcmin, b.transfer.gaussian_height_arcmin, f);
  }
  return s;
}

SensorOverrides::SensorOverrides(const std::vector<std::string>& assignments) {
  int n = 0;
  for (const std::string& a : assignments) {
    ++n;
    const std::string source = "--set " + std::to_string(n);
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError({source}, a, "expected key=value (a [sensor] key, e.g. noise=10)");
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    if (key == "preset") throw InputError({source}, key, "use --preset NAME to choose the preset");
    std::optional<TomlTable> table;
    try {
      table = read_toml_text(key + " = " + value + "\n", source);
    } catch (const InputError&) {
      // A bare word is a string: polarity=black-hot.
      if (value.find_first_of("\"'[]{}=") != std::string::npos) throw;
      table = read_toml_text(key + " = \"" + value + "\"\n", source);
    }
    SensorSettings probe;
    apply_sensor_table(*table, probe);
    table->finish();
    tables_.push_back(*table);
  }
}

SensorSettings SensorOverrides::apply(SensorSettings s) const {
  for (const TomlTable& t : tables_) {
    apply_sensor_table(t, s);
    check(t, s);
  }
  return s;
}

}  // namespace aeoss
