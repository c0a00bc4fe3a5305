#pragma once
/// The Object Compiler: reads a scene description (`terrain/<scene>/scene.toml`) and
/// compiles it into an `Environment`.
///
/// Schema (every key is checked; unknown keys are errors):
///
///     [scene]
///     name   = "missile-complex"
///     origin = { lat = 30.47, lon = -86.53, height = 20.0 }   # WGS84, ellipsoidal metres
///
///     [terrain]                       # flat ground at the origin's height
///     size  = { east = 20000.0, north = 20000.0 }             # metres, centred on the origin
///     tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }
///
///     [[object]]
///     model   = "box_building"        # a page of the model book (see model_book.hpp)
///     name    = "assembly-hall"
///     at      = { east = 120.0, north = -40.0 }               # metres from the origin
///     heading = 30.0                  # degrees clockwise from north of the length axis
///     size    = { ... }               # the model's parameters
///     tones.<group> = { day_bright = ..., day_dark = ..., night_bright = ..., night_dark = ... }
#include <filesystem>

#include "core/environment.hpp"
#include "core/toml_reader.hpp"

namespace aeoss {

/// Reads and compiles a scene file. Throws `InputError` naming file:line:column and key.
Environment compile_scene(const std::filesystem::path& file);

/// Compiles an already parsed scene document.
Environment compile_scene(const TomlTable& root);

}  // namespace aeoss
