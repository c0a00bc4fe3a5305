#include "scene/terrain.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace aeoss {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

namespace {

/// Reading one ESRI ASCII grid: the header, its checks, then the rows of heights. Every
/// error names the file, the line and the header key or row.
class GridReader {
 public:
  explicit GridReader(const std::filesystem::path& file) : file_(file), in_(file) {
    if (!in_) throw InputError({file.string()}, "", "cannot open grid file");
  }

  Grid read() {
    read_header();
    Grid grid;
    grid.file = file_;
    check_header(grid.field);
    read_heights(grid.field);
    return grid;
  }

 private:
  [[noreturn]] void fail(int at, const std::string& key, const std::string& what) const {
    throw InputError({file_.string(), at, 1}, key, what);
  }

  /// Header lines: a key and a number; the first line that starts with a number ends it.
  void read_header() {
    std::string line;
    data_start_ = in_.tellg();
    while (std::getline(in_, line)) {
      ++line_no_;
      std::istringstream words(line);
      std::string key, value, extra;
      if (!(words >> key)) {
        data_start_ = in_.tellg();
        continue;
      }
      if (parse_number(key)) {
        --line_no_;
        break;
      }
      if (!(words >> value) || (words >> extra))
        fail(line_no_, lower(key), "expected a key and one number");
      const std::string k = lower(key);
      static const char* known[] = {"ncols",     "nrows",     "xllcorner", "xllcenter",
                                    "yllcorner", "yllcenter", "cellsize",  "nodata_value"};
      if (std::find(std::begin(known), std::end(known), k) == std::end(known))
        fail(line_no_, k, "unknown grid header key");
      if (header_.count(k)) fail(line_no_, k, "repeated grid header key");
      const auto v = parse_number(value);
      if (!v) fail(line_no_, k, "expected a number, found \"" + value + "\"");
      header_[k] = *v;
      header_line_[k] = line_no_;
      data_start_ = in_.tellg();
    }
    header_end_ = line_no_;
  }

  double need(const std::string& k) {
    if (!header_.count(k)) fail(header_end_ + 1, k, "grid header is missing " + k);
    return header_[k];
  }

  int count(const std::string& k) {
    const double v = need(k);
    if (v != std::floor(v) || v < 2 || v > 100000)
      fail(header_line_[k], k, "must be a whole number from 2 to 100000");
    return static_cast<int>(v);
  }

  /// The header's values checked, into the field's size, spacing and origin (its
  /// heights allocated).
  void check_header(HeightField& f) {
    const int columns = count("ncols"), rows = count("nrows");
    // Limits, checked before anything is allocated: at most 16 777 216 heights (4096 ×
    // 4096, 128 MiB of doubles), and no more than the rest of the file has bytes (each
    // height takes at least one), so a short file never allocates more than 8 bytes for
    // each of its own.
    constexpr double max_cells = 16777216.0;
    const double cells = static_cast<double>(columns) * static_cast<double>(rows);
    if (cells > max_cells)
      fail(header_line_["nrows"], "nrows",
           std::to_string(columns) + " × " + std::to_string(rows) +
               " heights: at most 16777216 (4096 × 4096)");
    {
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(file_, ec);
      in_.clear();
      const auto header_bytes = static_cast<double>(data_start_);
      if (!ec && header_bytes >= 0 && cells > static_cast<double>(bytes) - header_bytes)
        fail(header_line_["nrows"], "nrows",
             std::to_string(columns) + " × " + std::to_string(rows) +
                 " heights cannot fit in the " +
                 std::to_string(static_cast<long long>(static_cast<double>(bytes) - header_bytes)) +
                 " bytes after the header");
    }
    const double cellsize = need("cellsize");
    if (!(cellsize > 0) || cellsize > 1.0e5)
      fail(header_line_["cellsize"], "cellsize", "must be greater than 0 and at most 100000 m");
    for (const char* k : {"xllcorner", "xllcenter", "yllcorner", "yllcenter"})
      if (header_.count(k) && std::abs(header_[k]) > 1.0e7)
        fail(header_line_[k], k, "must be within ±10 000 000 m of the scene origin");
    const bool x_centre = header_.count("xllcenter"), y_centre = header_.count("yllcenter");
    if (x_centre == static_cast<bool>(header_.count("xllcorner")))
      fail(header_end_ + 1, "xllcorner",
           "grid header needs exactly one of xllcorner and xllcenter");
    if (y_centre == static_cast<bool>(header_.count("yllcorner")))
      fail(header_end_ + 1, "yllcorner",
           "grid header needs exactly one of yllcorner and yllcenter");
    f.columns = columns;
    f.rows = rows;
    f.spacing = cellsize;
    f.west = x_centre ? header_["xllcenter"] : header_["xllcorner"] + cellsize / 2;
    f.south = y_centre ? header_["yllcenter"] : header_["yllcorner"] + cellsize / 2;
    f.heights.assign(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows), 0.0);
  }

  /// The rows of heights after the header, northern row first.
  void read_heights(HeightField& f) {
    const bool has_nodata = header_.count("nodata_value") > 0;
    const double nodata = has_nodata ? header_["nodata_value"] : 0.0;
    const int columns = f.columns, rows = f.rows;
    in_.clear();
    in_.seekg(data_start_);
    std::string line;
    int row = 0;  // file order: northern row first
    while (std::getline(in_, line)) {
      ++line_no_;
      std::istringstream words(line);
      std::string word;
      std::vector<double> values;
      int column = 0;
      while (words >> word) {
        ++column;
        const auto v = parse_number(word);
        if (!v)
          fail(line_no_, "row " + std::to_string(row + 1),
               "expected a number, found \"" + word + "\"");
        if (std::abs(*v) > 1.0e5)
          fail(line_no_, "row " + std::to_string(row + 1),
               "height " + word + " in column " + std::to_string(column) +
                   " is out of range: must be within ±100 000 m");
        if (has_nodata && *v == nodata)
          fail(line_no_, "row " + std::to_string(row + 1),
               "no-data height in column " + std::to_string(column) +
                   ": the terrain needs every height");
        values.push_back(*v);
      }
      if (values.empty()) continue;
      if (row >= rows) fail(line_no_, "nrows", "more rows than nrows = " + std::to_string(rows));
      if (static_cast<int>(values.size()) != columns)
        fail(line_no_, "row " + std::to_string(row + 1),
             "expected " + std::to_string(columns) + " heights (ncols), found " +
                 std::to_string(values.size()));
      const std::size_t south_row = static_cast<std::size_t>(rows - 1 - row);
      std::copy(values.begin(), values.end(),
                f.heights.begin() + static_cast<std::ptrdiff_t>(south_row * columns));
      ++row;
    }
    if (row != rows)
      fail(line_no_, "nrows",
           "expected " + std::to_string(rows) + " rows (nrows), found " + std::to_string(row));
  }

  const std::filesystem::path& file_;
  std::ifstream in_;
  std::map<std::string, double> header_;
  std::map<std::string, int> header_line_;
  int line_no_ = 0, header_end_ = 0;
  std::streampos data_start_;
};

}  // namespace

Grid read_esri_grid(const std::filesystem::path& file) { return GridReader(file).read(); }

namespace {

struct Plane {  // z = a + b (x - x0) + c (y - y0), grid units for x, y
  double a = 0, b = 0, c = 0, x0 = 0, y0 = 0;
  [[nodiscard]] double at(double x, double y) const { return a + b * (x - x0) + c * (y - y0); }
};

}  // namespace

double reference_height(const HeightField& f, double east, double north) {
  const double gx =
      std::clamp((east - f.west) / f.spacing, 0.0, static_cast<double>(f.columns - 1));
  const double gy = std::clamp((north - f.south) / f.spacing, 0.0, static_cast<double>(f.rows - 1));
  const int i = std::min(static_cast<int>(gx), f.columns - 2),
            j = std::min(static_cast<int>(gy), f.rows - 2);
  const double u = gx - i, v = gy - j;
  auto h = [&](int x, int y) { return f.heights[static_cast<std::size_t>(y) * f.columns + x]; };
  // Triangles (SW, SE, NE) below the diagonal (u >= v) and (SW, NE, NW) above it.
  if (u >= v) return h(i, j) + u * (h(i + 1, j) - h(i, j)) + v * (h(i + 1, j + 1) - h(i + 1, j));
  return h(i, j) + v * (h(i, j + 1) - h(i, j)) + u * (h(i + 1, j + 1) - h(i, j + 1));
}

namespace {

/// Row-major indices into a height field's vertices (columns × rows) and its cells
/// ((columns − 1) × (rows − 1)); (i, j) is column, row, row 0 southern.
struct GridIndex {
  int columns, rows;            ///< vertices
  int cell_columns, cell_rows;  ///< cells
  explicit GridIndex(const HeightField& f)
      : columns(f.columns), rows(f.rows), cell_columns(f.columns - 1), cell_rows(f.rows - 1) {}
  [[nodiscard]] std::size_t vertex(int i, int j) const {
    return static_cast<std::size_t>(j) * columns + i;
  }
  [[nodiscard]] std::size_t cell(int i, int j) const {
    return static_cast<std::size_t>(j) * cell_columns + i;
  }
  [[nodiscard]] std::size_t cells() const {
    return static_cast<std::size_t>(cell_columns) * static_cast<std::size_t>(cell_rows);
  }
  [[nodiscard]] bool on_edge(int i, int j) const {
    return i == 0 || j == 0 || i == columns - 1 || j == rows - 1;
  }
  /// The tile (row-major over tiles of terrain_tile_cells²) holding cell (i, j).
  [[nodiscard]] int tile(int i, int j) const {
    const int tiles_east = (cell_columns + terrain_tile_cells - 1) / terrain_tile_cells;
    return (j / terrain_tile_cells) * tiles_east + i / terrain_tile_cells;
  }
};

/// Cell (i, j)'s class: 0 where the terrain has no class grid.
int class_of(const TerrainTones& tt, const GridIndex& g, int i, int j) {
  return tt.cell_class.empty() ? 0 : tt.cell_class[g.cell(i, j)];
}

/// Grid point (i, j) at its height `z` as merged (ENU metres).
dvec3 grid_point(const HeightField& f, const GridIndex& g, const std::vector<double>& z, int i,
                 int j) {
  return dvec3(f.west + i * f.spacing, f.south + j * f.spacing, z[g.vertex(i, j)]);
}

using CellList = std::vector<std::pair<int, int>>;

/// The planar regions: per cell its region (−1: none), per vertex the plane it was put
/// on (−1: none), and the planes.
struct Regions {
  std::vector<int> region, owner;
  std::vector<Plane> planes;
  std::vector<int> plane_of;  ///< per region, its plane
  int count = 0;
};

/// Grows planar regions of cells of one class, cell by cell in row order.
class RegionGrower {
 public:
  RegionGrower(const HeightField& f, const TerrainTones& tt, double tolerance, bool pin_edge)
      : f_(f), tt_(tt), g_(f), tolerance_(tolerance), pin_edge_(pin_edge) {
    r_.region.assign(g_.cells(), -1);
    r_.owner.assign(f.heights.size(), -1);
    stamp_.assign(g_.cells(), -1);
  }

  Regions grow() {
    CellList best, tried;
    for (int j = 0; j < g_.cell_rows; ++j)
      for (int i = 0; i < g_.cell_columns; ++i) {
        if (r_.region[g_.cell(i, j)] >= 0) continue;
        const int shared = corner_plane(i, j);
        if (shared == -2) continue;
        int plane = shared;
        if (shared >= 0) {
          // Next to a region already placed: continue its plane if the cell fits it.
          if (!fits(r_.planes[static_cast<std::size_t>(shared)], i, j)) continue;
          grow_region(r_.planes[static_cast<std::size_t>(shared)], shared, i, j, best);
        } else {
          Plane p = fit({{i, j}}, i, j);
          if (!fits(p, i, j)) continue;
          plane = static_cast<int>(r_.planes.size());
          // Grow, refit the plane to everything grown, grow again: a plane from one cell
          // carries that cell's rounding as a slope error over the whole region.
          grow_region(p, plane, i, j, best);
          for (int pass = 0; pass < 3 && best.size() > 1; ++pass) {
            const Plane refit = fit(best, i, j);
            if (!fits(refit, i, j)) break;
            grow_region(refit, plane, i, j, tried);
            if (tried.size() <= best.size()) break;
            best.swap(tried);
            p = refit;
          }
          r_.planes.push_back(p);
        }
        const int r = r_.count++;
        r_.plane_of.push_back(plane);
        for (const auto& [ci, cj] : best) {
          r_.region[g_.cell(ci, cj)] = r;
          for (int dj = 0; dj <= 1; ++dj)
            for (int di = 0; di <= 1; ++di) r_.owner[g_.vertex(ci + di, cj + dj)] = plane;
        }
      }
    return std::move(r_);
  }

 private:
  [[nodiscard]] double height(int i, int j) const { return f_.heights[g_.vertex(i, j)]; }
  [[nodiscard]] int cell_class(int i, int j) const { return class_of(tt_, g_, i, j); }

  /// Whether the cell's corners lie on `p` (within the tolerance; pinned edge vertices
  /// exactly).
  [[nodiscard]] bool fits(const Plane& p, int i, int j) const {
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) {
        const int x = i + di, y = j + dj;
        const bool edge = pin_edge_ && g_.on_edge(x, y);
        if (std::abs(p.at(x, y) - height(x, y)) > (edge ? 1e-9 : tolerance_)) return false;
      }
    return true;
  }

  // owner[v]: the plane a vertex has been put on (-1: none). Regions of different classes
  // may share a plane, and so share vertices; regions on different planes never do.
  [[nodiscard]] bool free_for(int plane, int i, int j) const {
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) {
        const int o = r_.owner[g_.vertex(i + di, j + dj)];
        if (o >= 0 && o != plane) return false;
      }
    return true;
  }

  /// The one plane the cell's owned corners are on: -1 none owned, -2 several.
  [[nodiscard]] int corner_plane(int i, int j) const {
    int plane = -1;
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) {
        const int o = r_.owner[g_.vertex(i + di, j + dj)];
        if (o < 0) continue;
        if (plane >= 0 && o != plane) return -2;
        plane = o;
      }
    return plane;
  }

  /// Grows a region from a seed cell on plane p without committing it (stamps mark the
  /// trial's cells).
  void grow_region(const Plane& p, int plane, int si, int sj, CellList& out) {
    ++trial_;
    out.assign(1, {si, sj});
    stamp_[g_.cell(si, sj)] = trial_;
    for (std::size_t q = 0; q < out.size(); ++q) {
      const auto [ci, cj] = out[q];
      const int ni[] = {ci + 1, ci - 1, ci, ci}, nj[] = {cj, cj, cj + 1, cj - 1};
      for (int k = 0; k < 4; ++k) {
        const int x = ni[k], y = nj[k];
        if (x < 0 || y < 0 || x >= g_.cell_columns || y >= g_.cell_rows ||
            r_.region[g_.cell(x, y)] >= 0 || stamp_[g_.cell(x, y)] == trial_)
          continue;
        if (cell_class(x, y) != cell_class(si, sj) || !free_for(plane, x, y) || !fits(p, x, y))
          continue;
        stamp_[g_.cell(x, y)] = trial_;
        out.emplace_back(x, y);
      }
    }
  }

  /// Least-squares plane through the corners of a set of cells, about (x0, y0).
  [[nodiscard]] Plane fit(const CellList& set, double x0, double y0) const {
    double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, n = 0, sz = 0, sxz = 0, syz = 0;
    for (const auto& [ci, cj] : set)
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          const double x = ci + di - x0, y = cj + dj - y0, zz = height(ci + di, cj + dj);
          sxx += x * x, sxy += x * y, syy += y * y, sx += x, sy += y, n += 1, sz += zz,
              sxz += x * zz, syz += y * zz;
        }
    // Solve [[n sx sy] [sx sxx sxy] [sy sxy syy]] (a b c) = (sz sxz syz) by Cramer's rule.
    const dmat3 m(dvec3(n, sx, sy), dvec3(sx, sxx, sxy), dvec3(sy, sxy, syy));
    const double det = glm::determinant(m);
    Plane p{sz / n, 0.0, 0.0, x0, y0};
    if (std::abs(det) > 1e-9) {
      const dvec3 rhs(sz, sxz, syz);
      dmat3 ma = m, mb = m, mc = m;
      ma[0] = rhs, mb[1] = rhs, mc[2] = rhs;
      p.a = glm::determinant(ma) / det, p.b = glm::determinant(mb) / det,
      p.c = glm::determinant(mc) / det;
    }
    return p;
  }

  const HeightField& f_;
  const TerrainTones& tt_;
  GridIndex g_;
  double tolerance_;
  bool pin_edge_;
  Regions r_;
  std::vector<int> stamp_;
  int trial_ = 0;
};

/// Final heights: on a region's plane for its vertices, the grid's own elsewhere.
std::vector<double> flatten(const HeightField& f, const GridIndex& g, const Regions& r,
                            double& largest_shift) {
  std::vector<double> z(f.heights);
  largest_shift = 0.0;
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.columns; ++i)
      if (const int o = r.owner[g.vertex(i, j)]; o >= 0) {
        z[g.vertex(i, j)] = r.planes[static_cast<std::size_t>(o)].at(i, j);
        largest_shift =
            std::max(largest_shift, std::abs(z[g.vertex(i, j)] - f.heights[g.vertex(i, j)]));
      }
  return z;
}

/// A square block of cells: its first cell and side, in cells.
struct Block {
  int i0, j0, size;
};

/// The blocks that become faces: merged squares, and cells outside any region (two
/// triangles each); `used` marks every vertex that is a corner of a block.
struct Cover {
  std::vector<Block> squares, unmerged;
  /// Squares of one plane and class in one tile, merged (merge_rectangles).
  struct Rectangle {
    int i0, j0, east, north;
    std::int8_t ground;  ///< TerrainBlock::ground
  };
  std::vector<Rectangle> rectangles;
  std::vector<char> used;
};

/// Square blocks within each tile, quadtree-aligned: a block whose cells all belong to
/// one region is one face; any other block is cut into its four quarters, down to single
/// cells, which outside any region are two triangles. So no face crosses a tile's edge,
/// and the faces of a tile are the leaves of a quadtree (their front-to-back order).
Cover cover_with_squares(const GridIndex& g, const std::vector<int>& region, std::size_t vertices) {
  Cover out;
  out.used.assign(vertices, 0);
  auto one_region = [&](int i0, int j0, int size) {
    if (i0 + size > g.cell_columns || j0 + size > g.cell_rows) return -1;
    const int r = region[g.cell(i0, j0)];
    if (r < 0) return -1;
    for (int y = j0; y < j0 + size; ++y)
      for (int x = i0; x < i0 + size; ++x)
        if (region[g.cell(x, y)] != r) return -1;
    return r;
  };
  auto cover = [&](auto&& self, int i0, int j0, int size) -> void {
    if (i0 >= g.cell_columns || j0 >= g.cell_rows) return;
    if (size == 1 || one_region(i0, j0, size) >= 0) {
      if (region[g.cell(i0, j0)] >= 0) {
        out.squares.push_back({i0, j0, size});
        out.used[g.vertex(i0, j0)] = out.used[g.vertex(i0 + size, j0)] = 1;
        out.used[g.vertex(i0 + size, j0 + size)] = out.used[g.vertex(i0, j0 + size)] = 1;
      } else {
        out.unmerged.push_back({i0, j0, 1});
        for (int dj = 0; dj <= 1; ++dj)
          for (int di = 0; di <= 1; ++di) out.used[g.vertex(i0 + di, j0 + dj)] = 1;
      }
      return;
    }
    const int half = size / 2;
    self(self, i0, j0, half);
    self(self, i0 + half, j0, half);
    self(self, i0, j0 + half, half);
    self(self, i0 + half, j0 + half, half);
  };
  for (int j = 0; j < g.cell_rows; j += terrain_tile_cells)
    for (int i = 0; i < g.cell_columns; i += terrain_tile_cells)
      cover(cover, i, j, terrain_tile_cells);
  return out;
}

/// Merges the squares of one plane and class in one tile (one or more regions) into
/// fewer rectangles, where the tile's order allows it (TerrainTile) and where their faces
/// take one tone whatever their heights (the same at their lowest and highest points). A
/// rectangle takes the place of its first or its last cell in the quadtree's order; the
/// faces whose places that moves it past lie in the smallest quadtree node holding it, so
/// every grid point of that node must lie on the plane or on one side of it (nothing is
/// to check where the rectangle is the node). Each rectangle is the largest so allowed
/// left of the squares' cells (the first found in row order where several are as large),
/// at most 28 cells east and north together (so at most 56 corners along its sides); the
/// squares stay where that makes no fewer faces. Then every vertex a face has as a corner
/// is marked `used` again.
void merge_rectangles(const HeightField& f, const TerrainTones& tt, const GridIndex& g,
                      const Regions& r, const std::vector<double>& z, Cover& cover) {
  const double steep_cos = std::cos(tt.steep_slope * degrees);
  auto point = [&](int i, int j) { return grid_point(f, g, z, i, j); };
  // The squares by tile, plane and class (regions of one class may share a plane), in
  // their order.
  std::map<std::tuple<int, int, int>, std::vector<std::size_t>> groups;
  for (std::size_t k = 0; k < cover.squares.size(); ++k) {
    const Block& q = cover.squares[k];
    const int region = r.region[g.cell(q.i0, q.j0)];
    groups[{g.tile(q.i0, q.j0), r.plane_of[static_cast<std::size_t>(region)],
            class_of(tt, g, q.i0, q.j0)}]
        .push_back(k);
  }
  constexpr int side = terrain_tile_cells;
  constexpr int levels = std::countr_zero(static_cast<unsigned>(side)) + 1;
  std::vector<char> merged(cover.squares.size(), 0);
  std::vector<Cover::Rectangle> found;
  for (const auto& [key, squares] : groups) {
    if (squares.size() < 2) continue;
    const Block& first = cover.squares[squares.front()];
    const Plane& plane = r.planes[static_cast<std::size_t>(std::get<1>(key))];
    const int ti0 = first.i0 / side * side, tj0 = first.j0 / side * side;
    // One tone at the squares' lowest and highest points.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::size_t k : squares) {
      const Block& q = cover.squares[k];
      for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}}) {
        const double h = z[g.vertex(q.i0 + di * q.size, q.j0 + dj * q.size)];
        lo = std::min(lo, h), hi = std::max(hi, h);
      }
    }
    const int cls = std::get<2>(key);
    const dvec3 a = point(first.i0, first.j0), b = point(first.i0 + first.size, first.j0),
                c = point(first.i0 + first.size, first.j0 + first.size);
    const FourTones low = terrain_tones_for(tt, steep_cos, cls, a, b, c, lo);
    const FourTones high = terrain_tones_for(tt, steep_cos, cls, a, b, c, hi);
    if (!(low == high)) continue;
    // Per quadtree node of the tile (level l: 2^l cells a side), where its grid points lie
    // against the plane: bit 0 none below it, bit 1 none above it.
    std::array<std::array<std::array<char, side>, side>, levels> node_side{};
    for (int l = 0; l < levels; ++l) {
      const int s = 1 << l;
      for (int nj = 0; nj < side / s; ++nj)
        for (int ni = 0; ni < side / s; ++ni) {
          bool above = true, below = true;
          for (int j = tj0 + nj * s; j <= std::min(tj0 + (nj + 1) * s, g.cell_rows); ++j)
            for (int i = ti0 + ni * s; i <= std::min(ti0 + (ni + 1) * s, g.cell_columns); ++i) {
              const double d = z[g.vertex(i, j)] - plane.at(i, j);
              above = above && d >= 0.0, below = below && d <= 0.0;
            }
          node_side[l][nj][ni] = static_cast<char>((above ? 1 : 0) | (below ? 2 : 0));
        }
    }
    // The rectangle [i, i + w) × [j, j + h) of the tile's cells: 0 not allowed, else its
    // TerrainBlock::ground.
    auto ground_of = [&](int i, int j, int w, int h) -> int {
      int l = 0;
      while ((i >> l) != ((i + w - 1) >> l) || (j >> l) != ((j + h - 1) >> l)) ++l;
      const char where = node_side[l][j >> l][i >> l];
      if (w == h && w == (1 << l)) return (where & 2) != 0 && (where & 1) == 0 ? -1 : 1;
      return (where & 1) != 0 ? 1 : (where & 2) != 0 ? -1 : 0;
    };
    // The squares' cells, then the largest rectangles of them.
    std::array<std::array<char, side>, side> cell{};
    for (const std::size_t k : squares) {
      const Block& q = cover.squares[k];
      for (int j = q.j0; j < q.j0 + q.size; ++j)
        for (int i = q.i0; i < q.i0 + q.size; ++i) cell[j - tj0][i - ti0] = 1;
    }
    found.clear();
    for (;;) {
      int best = 0, bi = 0, bj = 0, bw = 0, bh = 0, bg = 0;
      for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i) {
          if (!cell[j][i]) continue;
          // Rectangles from (i, j) east and north: of each height, the widest allowed.
          int width = side;
          for (int h = 1; j + h <= side; ++h) {
            int w = 0;
            while (w < width && i + w < side && cell[j + h - 1][i + w]) ++w;
            width = std::min(width, w);
            if (width == 0) break;
            for (int wc = std::min(width, 28 - h); wc > 0 && wc * h > best; --wc)
              if (const int gr = ground_of(i, j, wc, h); gr != 0) {
                best = wc * h, bi = i, bj = j, bw = wc, bh = h, bg = gr;
                break;
              }
          }
        }
      if (best == 0) break;
      for (int j = bj; j < bj + bh; ++j)
        for (int i = bi; i < bi + bw; ++i) cell[j][i] = 0;
      found.push_back({ti0 + bi, tj0 + bj, bw, bh, static_cast<std::int8_t>(bg)});
    }
    if (found.size() >= squares.size()) continue;
    for (const std::size_t k : squares) merged[k] = 1;
    // A rectangle that is a square of the region stays that square.
    for (const Cover::Rectangle& q : found) {
      if (q.east == q.north) {
        bool square = false;
        for (const std::size_t k : squares) {
          const Block& s = cover.squares[k];
          if (s.i0 == q.i0 && s.j0 == q.j0 && s.size == q.east) merged[k] = 0, square = true;
        }
        if (square) continue;
      }
      cover.rectangles.push_back(q);
    }
  }
  std::vector<Block> kept;
  for (std::size_t k = 0; k < cover.squares.size(); ++k)
    if (!merged[k]) kept.push_back(cover.squares[k]);
  cover.squares.swap(kept);
  std::fill(cover.used.begin(), cover.used.end(), 0);
  auto corners = [&](int i0, int j0, int east, int north) {
    cover.used[g.vertex(i0, j0)] = cover.used[g.vertex(i0 + east, j0)] = 1;
    cover.used[g.vertex(i0 + east, j0 + north)] = cover.used[g.vertex(i0, j0 + north)] = 1;
  };
  for (const Block& q : cover.squares) corners(q.i0, q.j0, q.size, q.size);
  for (const Cover::Rectangle& q : cover.rectangles) corners(q.i0, q.j0, q.east, q.north);
  for (const Block& q : cover.unmerged) corners(q.i0, q.j0, 1, 1);
}

}  // namespace

FourTones terrain_tones_for(const TerrainTones& tt, double steep_cos, int cell_class,
                            const dvec3& a, const dvec3& b, const dvec3& c,
                            double centroid_height) {
  const dvec3 n = glm::normalize(glm::cross(b - a, c - a));
  if (tt.steep_slope < 90.0 && n.z < steep_cos) return tt.steep_tones;
  for (std::size_t k = 0; k < tt.classes.size(); ++k)
    if (tt.classes[k] == cell_class) return tt.class_tones[k];
  const FourTones* band = &tt.tones;
  for (const auto& [above, tones] : tt.bands)
    if (centroid_height > above) band = &tones;
  return *band;
}

namespace {

double mean_height(const std::vector<dvec3>& c) {
  double sum = 0.0;
  for (const dvec3& p : c) sum += p.z;
  return sum / static_cast<double>(c.size());
}

/// The faces of the cover on the final heights `z`: a square's corners are every used
/// vertex along its sides, counter-clockwise from its south-west corner.
std::vector<TerrainFace> emit_faces(const HeightField& f, const TerrainTones& tt,
                                    const GridIndex& g, const Cover& cover,
                                    const std::vector<double>& z) {
  auto point = [&](int i, int j) { return grid_point(f, g, z, i, j); };
  auto cls = [&](int i, int j) { return class_of(tt, g, i, j); };
  const double steep_cos = std::cos(tt.steep_slope * degrees);
  std::vector<TerrainFace> faces;
  // A square's or rectangle's corners: every used vertex along its sides, counter-clockwise
  // from its south-west corner.
  auto outline = [&](int i0, int j0, int i1, int j1) {
    std::vector<dvec3> c;
    for (int i = i0; i < i1; ++i)
      if (cover.used[g.vertex(i, j0)]) c.push_back(point(i, j0));
    for (int j = j0; j < j1; ++j)
      if (cover.used[g.vertex(i1, j)]) c.push_back(point(i1, j));
    for (int i = i1; i > i0; --i)
      if (cover.used[g.vertex(i, j1)]) c.push_back(point(i, j1));
    for (int j = j1; j > j0; --j)
      if (cover.used[g.vertex(i0, j)]) c.push_back(point(i0, j));
    return c;
  };
  for (const Block& q : cover.squares) {
    const int i1 = q.i0 + q.size, j1 = q.j0 + q.size;
    std::vector<dvec3> c = outline(q.i0, q.j0, i1, j1);
    // The block's own corners are the first of each side's run: SW, SE, NE are never
    // collinear.
    std::vector<dvec3> tri{point(q.i0, q.j0), point(i1, q.j0), point(i1, j1)};
    const double height = mean_height(c);
    faces.push_back(
        {std::move(c),
         terrain_tones_for(tt, steep_cos, cls(q.i0, q.j0), tri[0], tri[1], tri[2], height),
         g.tile(q.i0, q.j0),
         {q.i0, q.j0, q.size, TerrainBlock::Part::square}});
  }
  for (const Cover::Rectangle& q : cover.rectangles) {
    std::vector<dvec3> c = outline(q.i0, q.j0, q.i0 + q.east, q.j0 + q.north);
    const dvec3 sw = point(q.i0, q.j0), se = point(q.i0 + q.east, q.j0),
                ne = point(q.i0 + q.east, q.j0 + q.north);
    const double height = mean_height(c);
    faces.push_back({std::move(c),
                     terrain_tones_for(tt, steep_cos, cls(q.i0, q.j0), sw, se, ne, height),
                     g.tile(q.i0, q.j0),
                     {q.i0, q.j0, q.east, TerrainBlock::Part::rectangle, q.north, q.ground}});
  }
  for (const Block& q : cover.unmerged) {
    const int i = q.i0, j = q.j0;
    const dvec3 sw = point(i, j), se = point(i + 1, j), ne = point(i + 1, j + 1),
                nw = point(i, j + 1);
    const std::vector<dvec3> lower{sw, se, ne}, upper{sw, ne, nw};
    const FourTones lower_tones =
        terrain_tones_for(tt, steep_cos, cls(i, j), sw, se, ne, mean_height(lower));
    const FourTones upper_tones =
        terrain_tones_for(tt, steep_cos, cls(i, j), sw, ne, nw, mean_height(upper));
    // A cell on one plane (its diagonals' midpoints at one height, exactly) whose two
    // triangles take one tone is one square: they would meet along a seam of nothing.
    if (sw.z + ne.z == se.z + nw.z && lower_tones == upper_tones) {
      faces.push_back(
          {{sw, se, ne, nw}, lower_tones, g.tile(i, j), {i, j, 1, TerrainBlock::Part::square}});
      continue;
    }
    faces.push_back({lower, lower_tones, g.tile(i, j), {i, j, 1, TerrainBlock::Part::lower}});
    faces.push_back({upper, upper_tones, g.tile(i, j), {i, j, 1, TerrainBlock::Part::upper}});
  }
  return faces;
}

}  // namespace

std::vector<TerrainFace> terrain_faces(const HeightField& f, const TerrainTones& tt,
                                       double tolerance, bool pin_edge, TerrainStats& stats) {
  if (!(tolerance >= 0)) throw std::invalid_argument("terrain tolerance must be >= 0");
  const GridIndex g(f);
  const Regions regions = RegionGrower(f, tt, tolerance, pin_edge).grow();
  const std::vector<double> z = flatten(f, g, regions, stats.largest_shift);
  Cover cover = cover_with_squares(g, regions.region, f.heights.size());
  merge_rectangles(f, tt, g, regions, z, cover);
  std::vector<TerrainFace> faces = emit_faces(f, tt, g, cover, z);
  stats.cells = static_cast<int>(g.cells());
  stats.unmerged_faces = static_cast<int>(2 * g.cells());
  stats.faces = static_cast<int>(faces.size());
  stats.regions = regions.count;
  stats.tolerance = tolerance;
  return faces;
}

namespace {

/// The lowest and highest heights on the grid's edge.
std::pair<double, double> edge_range(const HeightField& f) {
  double lo = f.heights[0], hi = f.heights[0];
  auto edge = [&](int i, int j) {
    const double v = f.heights[static_cast<std::size_t>(j) * f.columns + i];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (int i = 0; i < f.columns; ++i) edge(i, 0), edge(i, f.rows - 1);
  for (int j = 0; j < f.rows; ++j) edge(0, j), edge(f.columns - 1, j);
  return {lo, hi};
}

bool level(const std::pair<double, double>& range) { return range.second - range.first <= 1e-6; }

}  // namespace

bool level_edge(const HeightField& f) { return level(edge_range(f)); }

bool add_surround(const HeightField& f, double east, double north, const FourTones& tones,
                  std::vector<TerrainFace>& faces, std::string& why) {
  const double gx0 = f.west, gy0 = f.south, gx1 = f.west + (f.columns - 1) * f.spacing,
               gy1 = f.south + (f.rows - 1) * f.spacing;
  const double E = east / 2, N = north / 2;
  if (gx0 < -E || gx1 > E || gy0 < -N || gy1 > N) {
    why = "the surround must contain the whole grid";
    return false;
  }
  const std::pair<double, double> edge = edge_range(f);
  const bool flat = level(edge);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < f.columns; ++i)
    sum += f.heights[static_cast<std::size_t>(i)] +
           f.heights[static_cast<std::size_t>(f.rows - 1) * f.columns + i],
        count += 2;
  // A sloping grid's surround: level at the mean edge height.
  const double H = flat ? edge.first : sum / count;
  // Every corner of the grid's faces that lies on its edge, per side.
  std::vector<dvec3> south, north_side, west, east_side;
  for (const TerrainFace& face : faces)
    for (const dvec3& p : face.corners) {
      if (p.y == gy0) south.push_back(p);
      if (p.y == gy1) north_side.push_back(p);
      if (p.x == gx0) west.push_back(p);
      if (p.x == gx1) east_side.push_back(p);
    }
  auto tidy = [](std::vector<dvec3>& v, auto less) {
    std::sort(v.begin(), v.end(), less);
    v.erase(std::unique(v.begin(), v.end(),
                        [](const dvec3& a, const dvec3& b) { return a.x == b.x && a.y == b.y; }),
            v.end());
  };
  tidy(south, [](const dvec3& a, const dvec3& b) { return a.x > b.x; });       // east to west
  tidy(north_side, [](const dvec3& a, const dvec3& b) { return a.x < b.x; });  // west to east
  tidy(west, [](const dvec3& a, const dvec3& b) { return a.y < b.y; });        // south to north
  tidy(east_side, [](const dvec3& a, const dvec3& b) { return a.y > b.y; });   // north to south
  auto emit = [&](std::vector<dvec3> c) {
    // Drop repeated corners (a strip side that coincides with the grid's edge).
    std::vector<dvec3> out;
    for (const dvec3& p : c)
      if (out.empty() || p.x != out.back().x || p.y != out.back().y) out.push_back(p);
    while (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y)
      out.pop_back();
    if (out.size() >= 3) faces.push_back({out, tones, -1, {}});
  };
  if (!flat) {
    // Each edge segment joins the outer rectangle's side (level at H) by two triangles;
    // each corner square by two more.
    auto triangle = [&](dvec3 a, dvec3 b, dvec3 c) {
      if (glm::cross(b - a, c - a).z < 0) std::swap(b, c);
      faces.push_back({{a, b, c}, tones, -1, {}});
    };
    auto strip = [&](const std::vector<dvec3>& side, auto outward) {
      for (std::size_t k = 0; k + 1 < side.size(); ++k) {
        const dvec3 a = side[k], b = side[k + 1], oa = outward(a), ob = outward(b);
        triangle(a, b, ob);
        triangle(a, ob, oa);
      }
    };
    if (gy0 > -N) strip(south, [&](const dvec3& p) { return dvec3(p.x, -N, H); });
    if (gy1 < N) strip(north_side, [&](const dvec3& p) { return dvec3(p.x, N, H); });
    if (gx0 > -E) strip(west, [&](const dvec3& p) { return dvec3(-E, p.y, H); });
    if (gx1 < E) strip(east_side, [&](const dvec3& p) { return dvec3(E, p.y, H); });
    auto corner = [&](double x, double y, double ox, double oy) {
      dvec3 c(x, y, f.height_at(x, y));
      for (const dvec3& p : y == gy0 ? south : north_side)
        if (p.x == x) c = p;  // the grid face's own corner, as merged
      if (x != ox && y != oy) {
        triangle(c, {x, oy, H}, {ox, oy, H});
        triangle(c, {ox, oy, H}, {ox, y, H});
      }
    };
    corner(gx0, gy0, -E, -N);
    corner(gx1, gy0, E, -N);
    corner(gx1, gy1, E, N);
    corner(gx0, gy1, -E, N);
    return true;
  }
  if (gy0 > -N) {
    std::vector<dvec3> c{{-E, -N, H}, {E, -N, H}, {E, gy0, H}};
    c.insert(c.end(), south.begin(), south.end());
    c.push_back({-E, gy0, H});
    emit(c);
  }
  if (gy1 < N) {
    std::vector<dvec3> c{{-E, gy1, H}};
    c.insert(c.end(), north_side.begin(), north_side.end());
    c.insert(c.end(), {{E, gy1, H}, {E, N, H}, {-E, N, H}});
    emit(c);
  }
  if (gx0 > -E) {
    std::vector<dvec3> c{{-E, gy0, H}};
    c.insert(c.end(), west.begin(), west.end());
    c.push_back({-E, gy1, H});
    emit(c);
  }
  if (gx1 < E) {
    std::vector<dvec3> c{{E, gy0, H}, {E, gy1, H}};
    c.insert(c.end(), east_side.begin(), east_side.end());
    emit(c);
  }
  return true;
}

}  // namespace aeoss
