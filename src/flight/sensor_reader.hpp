#pragma once
/// Reading the `[sensor]` table of a flight path: Frame 4's settings, starting from a
/// named preset, with optional overrides:
///
///     [sensor]
///     preset = "flir"                       # visual, flir, llltv
///     noise = 10.0                          # % of full scale
///     gain = 1.0
///     brightness = 0.0
///     bits = 8
///     kernel = { width = 5, height = 5, weights = [ ... ] }
///     sensitivity = [70, 75, 100, 85, 70, 95, 100, 95]   # % per line, repeating
#include "core/frame_spec.hpp"
#include "core/toml_reader.hpp"

namespace aeoss {

/// Frame 4's settings over a sequence's time.
struct SensorSchedule {
  SensorSettings base;  ///< the preset with the table's overrides
};

/// Reads and validates the table; throws `InputError` naming the key.
SensorSettings read_sensor_settings(const TomlTable& table);

/// Reads the flight path's sensor settings (the `[sensor]` table of `root`).
SensorSchedule read_sensor_schedule(const TomlTable& root);

/// The settings in force at `time` seconds into the sequence.
SensorSettings sensor_at(const SensorSchedule& schedule, double time);

}  // namespace aeoss
