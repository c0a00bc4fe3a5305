#pragma once
/// The Object Compiler: reads a scene description (`terrain/<scene>/scene.toml`) and
/// compiles it into an `Environment` — faces with four tones and vertex normals
/// (the seed's EDB) and priority information (its PRIF).
///
/// Schema (every key is checked; unknown keys are errors):
///
///     [scene]
///     name   = "missile-complex"
///     origin = { lat = 30.47, lon = -86.53, height = 20.0 }   # WGS84, ellipsoidal metres
///
///     [terrain]                       # flat ground at the origin's height ...
///     size  = { east = 20000.0, north = 20000.0 }             # metres, centred on the origin
///     tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }
///
///     [terrain]                       # ... or a height grid (see terrain.hpp for the format)
///     grid      = "ground.asc"        # path relative to this file
///     heights   = "relative"          # grid values are metres above the origin's height
///                                     # ("relative", default) or ellipsoidal ("ellipsoidal")
///     tolerance = 0.05                # merge tolerance, metres, 0..10 (default 0.05), or
///     error_px  = 0.5                 # levels of detail instead: each frame draws each
///                                     # 16-cell tile as the coarsest blocks whose height
///                                     # error spans at most this many elements, 0..100
///                                     # (scene/terrain_levels.hpp; the terrain is then
///                                     # compiled after the objects, and a surround needs
///                                     # a level grid edge)
///     size      = { east = 30000.0, north = 30000.0 }  # optional surround out to this
///                                     # rectangle: flat at a level edge's height, else sloping
///                                     # to the edge's mean height (see terrain.hpp)
///     tones     = { ... }             # default tones of the ground
///     classes   = "classes.asc"       # optional class grid, same header; a cell takes the
///                                     # class of its south-west sample (ground texture)
///     class_tones = { 1 = { ... }, 2 = { ... } }  # tones per class value (others: `tones`)
///     steep     = { slope = 25.0, tones = { ... } }  # faces steeper than slope (degrees)
///     bands     = [ { above = 4.0, tones = { ... } } ]  # faces whose centroid is higher than
///                                     # `above` metres (ascending; the highest that applies)
///                                     # Tone precedence: steep, a listed class, a band, `tones`.
///
///     [terrain]                       # ... or an elevation model GDAL reads (see dem.hpp)
///     dem       = "ground.tif"        # GeoTIFF, DTED, SRTM .hgt, VRT, ...; any CRS
///     vertical  = "egm96"             # "egm96", "egm2008" or "ellipsoid" (default by format)
///     extent    = { west = -5000.0, east = 5000.0, south = -5000.0, north = 5000.0 }
///     spacing   = 10.0                # ENU grid spacing, metres (default: the DEM's pixel)
///                                     # (tolerance or error_px, size, tones, steep, bands
///                                     # as for a grid)
///
///     [[buildings]]                   # footprints and roads from vector data (footprints.hpp)
///     source    = "town.osm"          # GeoJSON, OSM XML/PBF, shapefile, GeoPackage, ...
///
///     [[object]]
///     model   = "box_building"        # a page of the model book (see model_book.hpp)
///     name    = "assembly-hall"
///     at      = { east = 120.0, north = -40.0 }   # metres from the origin (within ±1e7), or
///     at      = { lat = 30.4702, lon = -86.5297 } # WGS84 degrees
///     height  = 0.0                   # metres above the terrain under `at` (default 0)
///     heading = 30.0                  # degrees clockwise from north of the length axis
///     size    = { ... }               # the model's parameters
///     tones.<group> = { day_bright = ..., day_dark = ..., night_bright = ..., night_dark = ... }
///     class   = "launcher"            # optional ground-truth class; default from the model
///                                     # (building, tank, dome, pad, road, sign, tower,
///                                     # missile, letter, structure), see analysis/truth.hpp
///
/// Compiled result: one `Object` per convex part (a model that is not convex is built of
/// parts, see solid_builder.hpp), one `Cluster` per object, and a tree of separating
/// planes over the solid layer's clusters (see priority.hpp). Decals (pads, roads) and
/// the terrain are not in the tree: they are ordered by layer, after every solid. The
/// terrain, when given as a grid, also fills `Environment::terrain` (the original grid
/// heights, for placing objects and flight-path points above the ground).
#include <filesystem>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/toml_reader.hpp"
#include "scene/terrain.hpp"

namespace aeoss {

/// What the compiler found and did, for `aeoss compile`.
struct CompileReport {
  int scene_objects = 0;  ///< [[object]] entries
  int priority_nodes = 0;
  int separating_planes = 0;  ///< nodes with a plane
  int leaves = 0;
  bool has_grid = false;
  TerrainStats terrain;
  std::vector<std::string> notes;     ///< what the compiler changed (splits)
  std::vector<std::string> warnings;  ///< what still renders but may look wrong
};

struct CompiledScene {
  Environment env;
  CompileReport report;
};

/// Reads and compiles a scene file. Throws `InputError` naming file:line:column and key.
Environment compile_scene(const std::filesystem::path& file);
/// Compiles an already parsed scene document.
Environment compile_scene(const TomlTable& root);

/// The same, with the compiler's report.
CompiledScene compile_scene_report(const std::filesystem::path& file);
CompiledScene compile_scene_report(const TomlTable& root);

}  // namespace aeoss
