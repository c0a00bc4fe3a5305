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

/// Reads and validates the table; throws `InputError` naming the key.
SensorSettings read_sensor_settings(const TomlTable& table);

}  // namespace aeoss
