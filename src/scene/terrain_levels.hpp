#pragma once
/// Terrain detail by screen-space error: each tile of the grid (`terrain_tile_cells`
/// cells a side) is a quadtree of square blocks, from the tile itself (level 4, 16
/// cells) down to single cells (level 0, as the reference surface). A block of 2^k
/// cells is drawn as two triangles on its corner grid points, split along its
/// south-west to north-east diagonal, like a cell. A tile whose sides are not multiples
/// of 2^k (at the grid's north and east edges) has no blocks of level k: its quadtrees
/// start at its coarsest level.
///
/// Each block carries its height error: the largest vertical distance from a grid point
/// in the block (its edges included) to its two triangles, made monotone (never below
/// one of its quarters'). A frame draws per tile the coarsest blocks whose error,
/// raised or lowered anywhere in the block and seen anywhere in the frame, moves a point
/// by at most `error_px` elements (app/frame_terrain.cpp bounds it from the block's least
/// depth and the up axis's direction on the screen, or from its nearest point): a block
/// is split into its quarters where it is in view and its error is too large.
///
/// No crack opens where blocks of different sizes meet, inside a tile or across tiles.
/// A grid point strictly inside a side of a drawn block is moved onto that side (its
/// height interpolated between the side's ends, which may themselves lie on a larger
/// block's side), and the larger block's triangles take the smaller blocks' corners
/// along the side as corners, so both sides have the same corners at the same points.
/// Tile corners are grid points at every level and never move. The surface on such a
/// side is therefore within the larger block's error, plus the moves of its ends.
///
/// Tones are chosen as for the merged terrain (`terrain.hpp`): steep, then the class of
/// the cell under the triangle's centroid, then a height band.
#include <bit>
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

/// Blocks of a tile that can be split (2 to 16 cells a side): 1 + 4 + 16 + 64.
constexpr int terrain_tile_blocks = 85;

/// The slot of a tile's block of 2^level cells (level 1 to 4) at (bi, bj) blocks from the
/// tile's south-west corner: level 4 first, then 3, 2 and 1, each south row first.
constexpr int terrain_block_slot(int level, int bi, int bj) {
  return (level == 4   ? 0
          : level == 3 ? 1
          : level == 2 ? 5
                       : 21) +
         bj * (terrain_tile_cells >> level) + bi;
}

/// The slot of a block of 2 cells or more (its south-west cell and size) in its tile.
constexpr int terrain_block_slot(const TerrainBlock& block) {
  const int level = std::countr_zero(static_cast<unsigned>(block.size));
  return terrain_block_slot(level, block.i0 % terrain_tile_cells >> level,
                            block.j0 % terrain_tile_cells >> level);
}

/// Which blocks a frame draws: per tile, one bit per block of 2 cells or more (by its
/// slot), set where the block is split into its four quarters. A tile's roots are its
/// blocks at its coarsest level; the bits of blocks no root reaches are not read.
struct TileSplit {
  std::uint64_t bits[2] = {0, 0};
  [[nodiscard]] bool split(int slot) const { return (bits[slot / 64] >> (slot % 64) & 1u) != 0; }
  void set(int slot) { bits[slot / 64] |= std::uint64_t{1} << (slot % 64); }
  friend bool operator==(const TileSplit&, const TileSplit&) = default;
};
using TerrainSelection = std::vector<TileSplit>;

struct TerrainLevels {
  double error_px = 0.5;  ///< elements: the largest projected height error a frame allows
  int tiles_east = 0, tiles_north = 0;
  /// Per tile (row-major, south row first): its coarsest level and its height bounds
  /// (metres, ENU up).
  std::vector<std::uint8_t> coarsest;
  std::vector<float> low, high;
  /// Per tile and block of 2 cells or more: the block's height error (metres), at
  /// tile * terrain_tile_blocks + terrain_block_slot (0 where the tile has no such block).
  std::vector<float> block_error;
  TerrainTones tones;
  /// The flat surround out to [-east/2, east/2] × [-north/2, north/2], when asked for
  /// (the grid's edge must then be level).
  std::optional<dvec2> surround;
  FourTones surround_tones;
  /// Where the terrain starts in the Environment (it is compiled after every object,
  /// so that a frame can replace it at the end of the lists).
  std::uint32_t first_vertex = 0, first_face = 0, first_object = 0;

  [[nodiscard]] int tiles() const { return tiles_east * tiles_north; }
  [[nodiscard]] double block_height_error(int tile, int slot) const {
    return block_error[static_cast<std::size_t>(tile) * terrain_tile_blocks +
                       static_cast<std::size_t>(slot)];
  }
};

/// The levels of a grid: every tile's error at every level. Throws std::invalid_argument
/// for error_px <= 0 or a grid of fewer than 2 × 2 points.
TerrainLevels build_terrain_levels(const HeightField& field, const TerrainTones& tones,
                                   double error_px);

/// Every tile at one level: its blocks coarser than `tile_levels[t]` (at most its
/// coarsest) split, its blocks at that level drawn.
TerrainSelection uniform_selection(const TerrainLevels& levels,
                                   const std::vector<std::uint8_t>& tile_levels);

/// The blocks `selection` draws in tile `tile`, south row first, then west to east (each
/// as its south-west cell, its size and Part::square).
std::vector<TerrainBlock> drawn_blocks(const HeightField& field, const TerrainLevels& levels,
                                       const TerrainSelection& selection, int tile);

/// The faces of the blocks `selection` draws (one split mask per tile), crack-free where
/// block sizes differ, each with its tile and block; then the surround's, if any. Faces
/// are grouped by tile, in tile order.
std::vector<TerrainFace> level_faces(const HeightField& field, const TerrainLevels& levels,
                                     const TerrainSelection& selection);

/// The same faces one at a time, in the same order (`emit` may take the corners).
void for_each_level_face(const HeightField& field, const TerrainLevels& levels,
                         const TerrainSelection& selection,
                         const std::function<void(TerrainFace&)>& emit);

/// Replaces the terrain of `env` (with `env.levels`: its last objects, one per tile, then
/// one per surround face) by the blocks `selection` draws, in place: the objects keep
/// their indices, names and clusters' places. Throws std::logic_error if the terrain's
/// object count would change.
void replace_terrain_faces(Environment& env, const TerrainSelection& selection);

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
