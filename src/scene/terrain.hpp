#pragma once
/// Terrain: ESRI ASCII height grids (`.asc`) and the ground's faces.
///
/// Grid file: a header of `ncols`, `nrows`, `xllcorner` or `xllcenter`, `yllcorner` or
/// `yllcenter`, `cellsize` and optionally `nodata_value` (any case, any order), then
/// `nrows` lines of `ncols` heights each, northern row first. The grid sits on the scene
/// origin: x and y are metres east and north of it; with `..corner`, samples are at
/// cell centres (corner + cellsize / 2). No-data heights are errors: the terrain needs
/// every height. Errors name the grid file, the line and the header key or row.
///
/// Faces: the grid surface is the grid's cells, each split into two triangles along its
/// south-west to north-east diagonal (the reference surface). Cells are merged: a region
/// of cells of one class whose samples all lie within `tolerance` (vertically) of one
/// plane becomes a few squares on that plane, with every corner of a neighbouring face
/// on its edge kept, so no crack opens. The squares are the leaves of a quadtree over
/// each tile of `terrain_tile_cells` × `terrain_tile_cells` cells (tiles start at the
/// grid's south-west cell): no face crosses a tile's edge. Regions on different planes
/// never share a vertex (a ring of unmerged cells lies between them); regions of
/// different classes on one plane may, since the shared vertex lies on both. So each
/// vertex is on one plane and moves at most `tolerance`, and therefore no point of the
/// surface moves by more than `tolerance`.
///
/// Within a tile, the squares of one plane and class are then drawn as fewer rectangles
/// (each the largest left, at most 28 cells east and north together) wherever the
/// tile's priority order allows it: the grid points of the smallest quadtree node
/// holding the rectangle lie on the plane or on one side of it (TerrainTile tells why),
/// and the region takes one tone at its lowest and highest points. An unmerged cell whose
/// corners lie on one plane and whose two triangles take one tone is one square. (A seam
/// between two faces of one plane and tone shows nothing, but the anti-aliased scan
/// draws every element along it as two edge fragments.)
#include <filesystem>
#include <string>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

/// A grid read from a file. `heights[row * columns + column]`, row 0 southern.
struct Grid {
  HeightField field;
  std::filesystem::path file;
};

/// Reads an ESRI ASCII grid. Throws `InputError` naming file and line.
Grid read_esri_grid(const std::filesystem::path& file);

/// What the merge did.
struct TerrainStats {
  int cells = 0;               ///< grid cells
  int unmerged_faces = 0;      ///< faces without merging: two triangles per cell
  int faces = 0;               ///< faces after merging (grid only, without the surround)
  int regions = 0;             ///< planar regions found
  double tolerance = 0.0;      ///< metres
  double largest_shift = 0.0;  ///< metres, the largest vertex move
};

/// Per-cell input to the face builder.
struct TerrainTones {
  std::vector<int> cell_class;  ///< per cell (row-major, (columns-1) x (rows-1)); empty: all 0
  std::vector<int> classes;     ///< class values that have tones
  std::vector<FourTones> class_tones;  ///< tones per entry of `classes`
  FourTones tones;                     ///< cells of no listed class
  double steep_slope = 90.0;           ///< degrees; faces steeper take `steep_tones`
  FourTones steep_tones;
  /// Height bands, ascending: a face whose centroid is higher than `first` metres (ENU
  /// up) takes `second` (the highest band that applies). Precedence: steep, then a listed
  /// class, then a height band, then `tones`.
  std::vector<std::pair<double, FourTones>> bands;
};

/// A terrain face's tones: `steep_tones` when its slope (from three of its corners,
/// counter-clockwise) exceeds `steep_slope` (`steep_cos` = cos(steep_slope)), then its
/// cell's class, then the highest band under `centroid_height`, then `tones`.
FourTones terrain_tones_for(const TerrainTones& tt, double steep_cos, int cell_class,
                            const dvec3& a, const dvec3& b, const dvec3& c, double centroid_height);

/// A corner polygon of the terrain surface, counter-clockwise from above, ENU metres.
struct TerrainFace {
  std::vector<dvec3> corners;
  FourTones tones;
  int tile = -1;       ///< the grid tile it lies in (row-major over tiles); -1: outside the grid
  TerrainBlock block;  ///< where in the tile
};

/// Merged faces of a height field. With `pin_edge`, vertices on the grid's edge keep their
/// heights exactly (so that a flat surround meets them). Throws std::invalid_argument for
/// tolerance < 0.
std::vector<TerrainFace> terrain_faces(const HeightField& field, const TerrainTones& tones,
                                       double tolerance, bool pin_edge, TerrainStats& stats);

/// The reference surface's height (two triangles per cell), for tests and checks.
double reference_height(const HeightField& field, double east, double north);

/// Whether every height on the grid's edge is the same (within 1e-6 m).
bool level_edge(const HeightField& field);

/// The surround from the grid's edge out to the rectangle [-east/2, east/2] x
/// [-north/2, north/2], sharing every edge vertex of `faces`: when the grid's edge is
/// level, four flat strips at its height; otherwise triangles from each edge segment to
/// the rectangle's sides, level at the edge's mean height. Fails (returns false, `why`
/// set) when the rectangle does not contain the grid.
bool add_surround(const HeightField& field, double east, double north, const FourTones& tones,
                  std::vector<TerrainFace>& faces, std::string& why);

}  // namespace aeoss
