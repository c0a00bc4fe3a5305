#pragma once
/// Terrain detail by screen-space error: each tile of the grid (`terrain_tile_cells`
/// cells a side) can be drawn at level 0 (every cell, two triangles each, as the
/// reference surface) up to level 4 (one square of 16 cells, two triangles). Level k
/// samples the grid every 2^k cells and splits each square along its south-west to
/// north-east diagonal, like a cell. A tile whose sides are not multiples of 2^k (at
/// the grid's north and east edges) has no level k.
///
/// Each tile and level carries its height error: the largest vertical distance from a
/// grid point in the tile (its edges included) to the level's surface, made monotone
/// (never below a finer level's). A frame picks per tile the coarsest level whose error,
/// raised or lowered anywhere in the tile and seen anywhere in the frame, moves a point
/// by at most `error_px` elements (app/frame_terrain.cpp bounds it from the tile's least
/// depth and the up axis's direction on the screen, or from its nearest point).
///
/// No crack opens where tiles of different levels meet. Along a shared side the finer
/// tile's vertices are moved onto the coarser tile's edge (heights interpolated along
/// it), and the coarser tile's triangles take the finer tile's vertices as corners, so
/// both sides have the same corners at the same points. Tile corners are grid points
/// at every level. The surface on such a side is therefore within the coarser tile's
/// error, and a triangle touching it within the sum of the two tiles' errors.
///
/// Tones are chosen as for the merged terrain (`terrain.hpp`): steep, then the class of
/// the cell under the triangle's centroid, then a height band.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/environment.hpp"
#include "scene/terrain.hpp"

namespace aeoss {

/// Coarsest level: a tile drawn as one square (2^4 = `terrain_tile_cells`).
constexpr int terrain_coarsest_level = 4;

struct TerrainLevels {
  double error_px = 0.5;  ///< elements: the largest projected height error a frame allows
  int tiles_east = 0, tiles_north = 0;
  /// Per tile (row-major, south row first): its coarsest level, its height bounds
  /// (metres, ENU up) and per level its height error (metres; levels above the
  /// coarsest repeat its error).
  std::vector<std::uint8_t> coarsest;
  std::vector<float> low, high;
  std::vector<float> error;  ///< tile * 5 + level
  TerrainTones tones;
  /// The flat surround out to [-east/2, east/2] × [-north/2, north/2], when asked for
  /// (the grid's edge must then be level).
  std::optional<dvec2> surround;
  FourTones surround_tones;
  /// Where the terrain starts in the Environment (it is compiled after every object,
  /// so that a frame can replace it at the end of the lists).
  std::uint32_t first_vertex = 0, first_face = 0, first_object = 0;

  [[nodiscard]] int tiles() const { return tiles_east * tiles_north; }
  [[nodiscard]] double tile_error(int tile, int level) const {
    return error[static_cast<std::size_t>(tile) * 5 + static_cast<std::size_t>(level)];
  }
};

/// The levels of a grid: every tile's error at every level. Throws std::invalid_argument
/// for error_px <= 0 or a grid of fewer than 2 × 2 points.
TerrainLevels build_terrain_levels(const HeightField& field, const TerrainTones& tones,
                                   double error_px);

/// The faces of the tiles at `tile_levels` (one per tile, each at most its coarsest),
/// crack-free where levels differ, each with its tile and block; then the surround's,
/// if any. Faces are grouped by tile, in tile order.
std::vector<TerrainFace> level_faces(const HeightField& field, const TerrainLevels& levels,
                                     const std::vector<std::uint8_t>& tile_levels);

/// The same faces one at a time, in the same order (`emit` may take the corners).
void for_each_level_face(const HeightField& field, const TerrainLevels& levels,
                         const std::vector<std::uint8_t>& tile_levels,
                         const std::function<void(TerrainFace&)>& emit);

/// Replaces the terrain of `env` (with `env.levels`: its last objects, one per tile, then
/// one per surround face) by the tiles at `tile_levels`, in place: the objects keep their
/// indices, names and clusters' places. Throws std::logic_error if the terrain's object
/// count would change.
void replace_terrain_faces(Environment& env, const std::vector<std::uint8_t>& tile_levels);

/// Appends the terrain faces as the compiler does: one object per grid tile (its
/// faces in block order) and one per face outside the grid; sets `env.tiles`. Returns
/// the first object added.
std::uint32_t append_terrain_objects(Environment& env, std::vector<TerrainFace> faces,
                                     const SourceLocation& where);

/// Appends terrain with levels after every other object, each tile at its coarsest level
/// (`TerrainLevels::coarsest`: the terrain independent of any viewpoint), records where
/// it starts and sets `env.levels`; `env.terrain` must hold the grid. Returns the faces
/// added.
std::size_t append_terrain_levels(Environment& env, std::shared_ptr<TerrainLevels> levels,
                                  const SourceLocation& where);

}  // namespace aeoss
