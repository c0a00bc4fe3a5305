#pragma once
/// Reading the `[sensor]` table of a flight path: Frame 4's settings, starting from a
/// named preset, with optional overrides, and keyed over time:
///
///     [sensor]
///     preset = "flir"                  # visual, flir, llltv (also spelled lllltv)
///     kernel = { width = 5, height = 5, weights = [ ... ] }   # explicit, odd sides
///     kernel = { gaussian = [2.5, 1.85] }   # arcmin of significant return, across × down
///     kernel = { uniform = [5, 5] }         # elements, odd
///     sensitivity = [70, 75, 100, 85, 70, 95, 100, 95]   # % per line, repeating
///     column_sensitivity = [100, 90]        # % per column, repeating (default none)
///     noise = 25.0                          # % of full scale (standard deviation)
///     noise_model = "additive"              # or "signal-dependent"
///     noise_shape = "gaussian"              # or "uniform"
///     gain = 1.0                            # display = gain * signal + brightness
///     brightness = 0.0
///     auto_gain = false                     # true: follow the scene's tone range
///     auto_gain_window = 15                 # frames averaged
///     auto_gain_percentiles = [2.0, 98.0]   # mapped to black and white
///     polarity = "white-hot"                # or "black-hot"
///     bits = 8                              # 1 to 16
///
///     [[sensor.key]]                        # any of the keys above but preset, at a time
///     time = 4.0                            # seconds; strictly increasing, > 0
///     noise = 40.0
///
/// The table itself holds at time 0. Each key starts from the settings of the key
/// before it (so a key names only what changes). Between two keys, `noise`, `gain`,
/// `brightness`, the Gaussian's size (when both keys use one) and the automatic-gain
/// percentiles interpolate linearly in time; every other setting holds the earlier
/// key's value until the next key. After the last key its settings hold.
///
/// The same keys, as `key=value`, are the command line's `--set` overrides.
#include <string>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/toml_reader.hpp"

namespace aeoss {

struct SensorKey {
  double time = 0.0;  ///< seconds from the sequence start
  SensorSettings settings;
};

/// Frame 4's settings over a sequence's time.
struct SensorSchedule {
  SensorSettings base;          ///< the preset with the table's overrides, at time 0
  std::vector<SensorKey> keys;  ///< later keys, times increasing
};

/// Reads and validates a `[sensor]`-style table without keys; throws `InputError`
/// naming the key.
SensorSettings read_sensor_settings(const TomlTable& table);

/// Reads the flight path's sensor settings (the `[sensor]` table of `root` and its
/// `[[sensor.key]]` entries).
SensorSchedule read_sensor_schedule(const TomlTable& root);

/// The settings in force at `time` seconds into the sequence.
SensorSettings sensor_at(const SensorSchedule& schedule, double time);

/// Applies every setting present in `table` (any key of `[sensor]` but `preset`) on top
/// of `settings`. Does not validate the result or finish the table.
void apply_sensor_table(const TomlTable& table, SensorSettings& settings);

/// Command-line overrides, `key=value` each, with TOML values (a bare word is taken as
/// a string: `polarity=black-hot`). Errors name `--set:N:column` (N: which override).
class SensorOverrides {
 public:
  SensorOverrides() = default;
  /// Parses and checks every override against `probe` settings; throws `InputError`.
  explicit SensorOverrides(const std::vector<std::string>& assignments);
  /// The settings with the overrides applied, validated; throws `InputError`.
  [[nodiscard]] SensorSettings apply(SensorSettings settings) const;
  [[nodiscard]] bool empty() const { return tables_.empty(); }

 private:
  std::vector<TomlTable> tables_;
};

}  // namespace aeoss
