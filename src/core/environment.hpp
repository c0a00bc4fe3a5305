#pragma once
/// The compiled environment: the seed's Extended Data Base (spatial and tonal data)
/// and the priority information every frame is rendered from. Produced by
/// `src/scene/` (the Object Compiler); read by illumination, view and ray casting.
///
/// All positions are metres in the scene's local east-north-up frame about `origin`.
/// Faces are convex planar polygons, wound counter-clockwise seen from outside, so
/// that `normal` points out of the solid: `dot(normal, p) == offset` on the plane.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"

namespace aeoss {

/// WGS84 latitude and longitude in degrees, ellipsoidal height in metres.
struct Geodetic {
  double lat = 0.0;
  double lon = 0.0;
  double height = 0.0;
};

/// The four tones of a face on the 0–255 scale (the seed's day-bright, day-dark,
/// night-bright, night-dark).
struct FourTones {
  float day_bright = 0.0f;
  float day_dark = 0.0f;
  float night_bright = 0.0f;
  float night_dark = 0.0f;
  friend bool operator==(const FourTones&, const FourTones&) = default;
};

/// Explicit priority layers, nearest first when objects of different layers overlap
/// on screen: solids before decals (pads, roads) before the terrain they lie on.
enum class Layer : std::uint8_t { solid = 0, decal = 1, terrain = 2 };

struct Face {
  std::vector<std::uint32_t> vertices;  ///< indices into Environment::vertices, CCW from outside
  /// Unit normals of the smooth surface the face approximates, one per corner (the
  /// seed's curvature simulation); empty for a flat-shaded face.
  std::vector<dvec3> vertex_normals;
  dvec3 normal{0.0};    ///< unit outward normal
  double offset = 0.0;  ///< plane: dot(normal, p) == offset
  FourTones tones;
  std::uint32_t object = 0;  ///< index into Environment::objects
};

struct Object {
  std::string name;
  SourceLocation where;  ///< where the scene file defines it
  Layer layer = Layer::solid;
  std::uint32_t first_face = 0;
  std::uint32_t face_count = 0;
  dvec3 centroid{0.0};
  dvec3 bounds_min{0.0};
  dvec3 bounds_max{0.0};
  std::uint32_t cluster = 0;  ///< index into Environment::clusters
  /// Ground-truth class (last, so that positional initializers of the rest still hold):
  /// the object's `class` key, or its model's (building, tank, ...); empty for the
  /// terrain, whose class is `terrain` (see analysis/truth.hpp).
  std::string category = {};
};

/// A group of objects ordered as one unit by the priority tree (the seed's "groups").
struct Cluster {
  std::string name;
  std::vector<std::uint32_t> objects;
  Layer layer = Layer::solid;
  dvec3 centroid{0.0};
  dvec3 bounds_min{0.0};
  dvec3 bounds_max{0.0};
  /// The distinct corners of its objects' faces (indices into Environment::vertices),
  /// lowest first (by up, then by index): whether every corner lies above a plane that
  /// faces up is mostly settled by the first.
  std::vector<std::uint32_t> corners;
};

/// One node of the tree of separating planes over clusters (the seed's PRIF). A node
/// with a plane splits its clusters: those wholly on the plane's front side
/// (dot(normal, p) > offset) under `front`, the rest under `back`; from a viewpoint on
/// the front side the front subtree has priority (is nearer), and the other way about.
/// A leaf (front == back == -1) holds clusters no plane separates; the view stage orders
/// those by distance to their centroids.
struct PriorityNode {
  dvec3 normal{0.0};
  double offset = 0.0;
  std::int32_t front = -1;              ///< child node index, or -1
  std::int32_t back = -1;               ///< child node index, or -1
  std::vector<std::uint32_t> clusters;  ///< leaf only
  dvec3 bounds_min{0.0};                ///< bounds of every cluster under the node
  dvec3 bounds_max{0.0};
  int faces = 0;  ///< faces of every cluster under the node
  int units = 0;  ///< clusters under the node
  [[nodiscard]] bool is_leaf() const { return front < 0 && back < 0; }
};

/// Two clusters that no plane separates and whose bounds overlap (interpenetrating).
struct UnseparatedPair {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
};

/// The heights of a grid: a vector of doubles whose copies share one buffer until one
/// of them is changed, so that a frame's environment (a copy of the compiled scene,
/// app/frame_terrain.hpp) does not copy the grid. Reading never copies; writing through
/// a shared copy first makes it its own.
class GridHeights {
 public:
  GridHeights() = default;
  GridHeights(std::initializer_list<double> values)
      : data_(std::make_shared<std::vector<double>>(values)) {}
  GridHeights& operator=(std::initializer_list<double> values) {
    data_ = std::make_shared<std::vector<double>>(values);
    return *this;
  }
  [[nodiscard]] std::size_t size() const { return data_ ? data_->size() : 0; }
  [[nodiscard]] bool empty() const { return size() == 0; }
  const double& operator[](std::size_t i) const { return (*data_)[i]; }
  double& operator[](std::size_t i) { return own()[i]; }
  [[nodiscard]] std::vector<double>::const_iterator begin() const { return values().begin(); }
  [[nodiscard]] std::vector<double>::const_iterator end() const { return values().end(); }
  std::vector<double>::iterator begin() { return own().begin(); }
  std::vector<double>::iterator end() { return own().end(); }
  void assign(std::size_t n, double value) { own().assign(n, value); }
  void resize(std::size_t n) { own().resize(n); }
  void push_back(double value) { own().push_back(value); }
  [[nodiscard]] const std::vector<double>& values() const {
    static const std::vector<double> none;
    return data_ ? *data_ : none;
  }
  operator const std::vector<double>&() const { return values(); }  // NOLINT: a vector's reader
  bool operator==(const GridHeights& other) const { return values() == other.values(); }

 private:
  std::vector<double>& own() {
    if (!data_)
      data_ = std::make_shared<std::vector<double>>();
    else if (data_.use_count() > 1)
      data_ = std::make_shared<std::vector<double>>(*data_);
    return *data_;
  }
  std::shared_ptr<std::vector<double>> data_;
};

/// Terrain heights on a regular grid in the ENU frame (metres above the origin's
/// height), for placing objects and flight-path points above the terrain. Row 0 is the
/// southern row; `heights[row * columns + column]` is at
/// (west + column * spacing, south + row * spacing). Empty: flat ground at up = 0.
struct HeightField {
  double west = 0.0;
  double south = 0.0;
  double spacing = 1.0;
  int columns = 0;
  int rows = 0;
  GridHeights heights;

  [[nodiscard]] bool empty() const { return heights.empty(); }
  /// Bilinear height at (east, north), clamped to the grid's edge; 0 when empty.
  [[nodiscard]] double height_at(double east, double north) const;
};

/// Where a terrain face lies in its tile's quadtree of grid cells: a square block of
/// `size` cells from cell (i0, j0), or one of a cell's two triangles (split along its
/// south-west to north-east diagonal: `lower` is the south-east one).
struct TerrainBlock {
  /// A square of one plane, a cell's south-east or north-west triangle, or a rectangle of
  /// one plane (merged terrain: `size` cells east, `north` cells north).
  enum class Part : std::uint8_t { square, lower, upper, rectangle };
  int i0 = 0;
  int j0 = 0;
  int size = 1;
  Part part = Part::square;
  int north = 0;  ///< a rectangle's cells north
  /// A rectangle's place in its tile's order, from where the smallest quadtree node
  /// holding it lies against its plane: +1 every grid point of the node on or above the
  /// plane, −1 on or below (see TerrainTile).
  std::int8_t ground = 0;
};

/// Side of a terrain tile, in grid cells (a power of two); tiles start at the grid's
/// south-west cell.
constexpr int terrain_tile_cells = 16;

/// A tile of the terrain grid: one object whose faces are the leaves of a quadtree over
/// the tile's cells, `blocks[k]` for the object's face `first_face + k`. From any
/// viewpoint, the faces in the quadtree's front-to-back order (at each node, the
/// quarter the viewpoint is in, or nearest, first; the opposite quarter last) are in
/// priority order: a face can hide only faces after it.
///
/// A rectangle (merged terrain) is a union of such leaves on one plane. It takes the place
/// of its first leaf in that order or of its last, which moves it past faces of the
/// smallest quadtree node holding it only; every grid point of that node lies on the
/// plane or on one side of it (`ground`). A ray that meets the plane passes from the
/// sensor's side to the other; so where the node lies on the sensor's side, nothing of it
/// lies behind the rectangle and it goes last, and where the node lies on the other side,
/// nothing of it lies in front and it goes first.
struct TerrainTile {
  std::uint32_t object = 0;
  std::vector<TerrainBlock> blocks;
};

struct TerrainLevels;

struct Environment {
  std::string name;
  Geodetic origin;
  HeightField terrain;
  std::vector<dvec3> vertices;
  std::vector<Face> faces;
  std::vector<Object> objects;
  std::vector<Cluster> clusters;
  /// The separating-plane tree, root first; empty: order clusters by layer, then by
  /// distance to their centroids.
  std::vector<PriorityNode> priority;
  std::vector<UnseparatedPair> unseparated;
  /// The terrain grid's tiles (empty without a grid); `terrain` gives their cells' place.
  std::vector<TerrainTile> tiles;
  /// Set: the terrain has levels of detail (scene/terrain_levels.hpp). Its objects,
  /// faces and vertices are the last ones, here at each tile's coarsest level; a frame
  /// replaces them with the levels its viewpoint asks for (app/frame_terrain.hpp).
  std::shared_ptr<const TerrainLevels> levels;
};

}  // namespace aeoss
