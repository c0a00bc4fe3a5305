#include "scene/dem.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "scene/gdal_support.hpp"

namespace aeoss {

namespace {

using gdal_support::make_transform;
using gdal_support::QuietGdal;
using gdal_support::register_gdal;
using gdal_support::Transform;

/// A CRS from "EPSG:...", longitude before latitude (x, y) whatever the authority says.
OGRSpatialReference crs(const char* definition) {
  OGRSpatialReference s;
  if (s.SetFromUserInput(definition) != OGRERR_NONE)
    throw std::runtime_error(std::string("PROJ does not know ") + definition);
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

/// The geoid's height above the ellipsoid through PROJ: a point at height 0 above the
/// geoid, taken to WGS84 ellipsoidal height (EPSG:4979). Ballpark transformations (which
/// PROJ falls back to, with a zero undulation, when the grid is missing) are refused.
class Geoid {
 public:
  explicit Geoid(const std::string& vertical) {
    const char* source = vertical == "egm96" ? "EPSG:4326+5773" : "EPSG:4326+3855";
    const char* grid =
        vertical == "egm96" ? "us_nga_egm96_15.tif (or egm96_15.gtx)" : "us_nga_egm08_25.tif";
    const OGRSpatialReference from = crs(source), to = crs("EPSG:4979");
    transform_ = make_transform(from, to, false);
    double lon = 0.0, lat = 0.0, z = 0.0;
    if (!transform_ || !transform_->Transform(1, &lon, &lat, &z))
      throw std::runtime_error("PROJ cannot convert " + vertical +
                               " heights to ellipsoidal: its geoid grid " + grid +
                               " is not installed (Debian's proj-data ships egm96_15.gtx "
                               "only); use vertical = \"egm96\", or convert the DEM first");
  }
  /// Undulations at `n` points (degrees), in place in `z` (metres).
  bool at(std::size_t n, double* lon, double* lat, double* z) const {
    std::fill(z, z + n, 0.0);
    std::vector<int> ok(n, 0);
    const bool all = transform_->Transform(static_cast<int>(n), lon, lat, z, ok.data());
    return all && std::all_of(ok.begin(), ok.end(), [](int v) { return v != 0; });
  }

 private:
  Transform transform_;
};

bool ends_with_any(std::string name, const std::vector<std::string>& suffixes) {
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const std::string& s : suffixes)
    if (name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return true;
  return false;
}

struct LatticeNode {
  double px0 = 0, py0 = 0, px1 = 0, py1 = 0;  ///< pixel position at u = 0 and u = probe
  double h0 = 0, h1 = 0;                      ///< geodetic height at u = 0 and u = probe
  double undulation = 0;
};

constexpr double probe = 1000.0;  ///< metres: the second height of the lattice

}  // namespace

double geoid_undulation(const std::string& vertical, double lat, double lon) {
  register_gdal();
  QuietGdal quiet;
  const Geoid geoid(vertical);
  double z = 0.0;
  if (!geoid.at(1, &lon, &lat, &z)) throw std::runtime_error("PROJ failed at the point");
  return z;
}

Grid load_dem(const DemRequest& request, const Geodetic& origin, DemInfo* info) {
  register_gdal();
  QuietGdal quiet;
  const std::string name = request.file.string();
  auto fail = [&](const std::string& what) -> void {
    throw InputError(request.where, "dem", name + ": " + what);
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(request.file, ec)) fail("cannot open DEM file");
  const GDALDatasetUniquePtr ds(GDALDataset::Open(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) fail("GDAL cannot open it as a raster" + QuietGdal::last());
  const int width = ds->GetRasterXSize(), height = ds->GetRasterYSize();
  if (ds->GetRasterCount() < 1 || width < 2 || height < 2)
    fail("needs one band of at least 2 x 2 heights");
  double gt[6], inv[6];
  if (ds->GetGeoTransform(gt) != CE_None || !GDALInvGeoTransform(gt, inv))
    fail("has no georeferencing (no geotransform)");
  const OGRSpatialReference* raster_crs = ds->GetSpatialRef();
  if (!raster_crs || raster_crs->IsEmpty()) fail("has no coordinate reference system");
  OGRSpatialReference horizontal(*raster_crs);
  std::string raster_vertical;
  if (horizontal.IsCompound()) {
    if (const char* v = horizontal.GetAttrValue("COMPD_CS|VERT_CS")) raster_vertical = v;
    horizontal.StripVertical();
  }
  horizontal.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference wgs84 = crs("EPSG:4326");
  bool ballpark_to = false, ballpark_from = false;
  const Transform to_raster = gdal_support::transform_between(wgs84, horizontal, ballpark_to);
  const Transform from_raster = gdal_support::transform_between(horizontal, wgs84, ballpark_from);
  const char* crs_name = horizontal.GetName();
  if (!to_raster || !from_raster)
    fail(std::string("PROJ cannot transform between WGS84 and its CRS \"") +
         (crs_name ? crs_name : "?") + "\"" + QuietGdal::last());
  if ((ballpark_to || ballpark_from) && info)
    info->warnings.push_back(request.where.str() + ": dem: " + name + ": " +
                             gdal_support::ballpark_warning(horizontal));

  // The vertical reference: the user's, else the raster's own, else by format.
  const std::string driver = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "";
  std::string vertical = request.vertical;
  if (vertical.empty()) {
    bool dted_or_srtm = driver == "DTED" || driver == "SRTMHGT";
    if (char** files = ds->GetFileList()) {
      for (char** f = files; *f; ++f)
        dted_or_srtm |= ends_with_any(*f, {".dt0", ".dt1", ".dt2", ".hgt", ".hgt.zip"});
      CSLDestroy(files);
    }
    if (raster_vertical.find("EGM96") != std::string::npos)
      vertical = "egm96";
    else if (raster_vertical.find("EGM2008") != std::string::npos)
      vertical = "egm2008";
    else
      vertical = dted_or_srtm ? "egm96" : "ellipsoid";
  }
  std::unique_ptr<Geoid> geoid;
  if (vertical != "ellipsoid") {
    try {
      geoid = std::make_unique<Geoid>(vertical);
    } catch (const std::runtime_error& e) {
      throw InputError(request.vertical.empty() ? request.where : request.vertical_where,
                       request.vertical.empty() ? "dem" : "vertical",
                       name + " (heights above " + vertical + "): " + e.what());
    }
  }

  const GeographicLib::LocalCartesian enu(origin.lat, origin.lon, origin.height);
  // ENU position (u = 0) of a raster pixel position; false when PROJ fails.
  auto pixel_to_enu = [&](double px, double py, double& e, double& n) {
    double x = gt[0] + px * gt[1] + py * gt[2], y = gt[3] + px * gt[4] + py * gt[5];
    if (!from_raster->Transform(1, &x, &y)) return false;
    double u = 0.0;
    enu.Forward(y, x, origin.height, e, n, u);
    return std::isfinite(e) && std::isfinite(n);
  };

  double spacing = request.spacing;
  if (spacing <= 0.0) {
    double x = origin.lon, y = origin.lat;
    if (!to_raster->Transform(1, &x, &y)) fail("PROJ cannot place the scene origin in its CRS");
    const double px = std::clamp(std::floor(inv[0] + inv[1] * x + inv[2] * y), 0.0, width - 2.0);
    const double py = std::clamp(std::floor(inv[3] + inv[4] * x + inv[5] * y), 0.0, height - 2.0);
    double e0 = 0.0, n0 = 0.0, e1 = 0.0, n1 = 0.0, e2 = 0.0, n2 = 0.0;
    if (!pixel_to_enu(px + 0.5, py + 0.5, e0, n0) || !pixel_to_enu(px + 1.5, py + 0.5, e1, n1) ||
        !pixel_to_enu(px + 0.5, py + 1.5, e2, n2))
      fail("PROJ cannot place its pixels in the scene's frame");
    spacing = std::min(std::hypot(e1 - e0, n1 - n0), std::hypot(e2 - e0, n2 - n0));
    spacing = std::max(0.01, std::round(spacing * 100.0) / 100.0);
  }

  EnuRectangle extent;
  if (request.extent) {
    extent = *request.extent;
  } else {
    // The raster's area in ENU: each edge's innermost point bounds its side; one spacing
    // in from there, so that heights shifting a node along the ENU vertical stay inside.
    struct Edge {
      double mean_e = 0, mean_n = 0, min_e = 1e300, max_e = -1e300, min_n = 1e300, max_n = -1e300;
    };
    Edge edges[4];
    const int steps = 64;
    for (int k = 0; k < 4; ++k)
      for (int s = 0; s <= steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        const double px = k == 0 ? 0.0 : k == 1 ? width : t * width;
        const double py = k == 2 ? 0.0 : k == 3 ? height : t * height;
        double e, n;
        if (!pixel_to_enu(px, py, e, n)) fail("PROJ cannot place its edges in the scene's frame");
        Edge& g = edges[k];
        g.mean_e += e / (steps + 1);
        g.mean_n += n / (steps + 1);
        g.min_e = std::min(g.min_e, e);
        g.max_e = std::max(g.max_e, e);
        g.min_n = std::min(g.min_n, n);
        g.max_n = std::max(g.max_n, n);
      }
    auto pick = [&](auto key) {
      int best = 0;
      for (int k = 1; k < 4; ++k)
        if (key(edges[k]) < key(edges[best])) best = k;
      return best;
    };
    const Edge& w = edges[pick([](const Edge& g) { return g.mean_e; })];
    const Edge& e = edges[pick([](const Edge& g) { return -g.mean_e; })];
    const Edge& s = edges[pick([](const Edge& g) { return g.mean_n; })];
    const Edge& n = edges[pick([](const Edge& g) { return -g.mean_n; })];
    extent = {w.max_e + spacing, e.min_e - spacing, s.max_n + spacing, n.min_n - spacing};
    if (!(extent.east > extent.west && extent.north > extent.south))
      fail("covers too little ground for a grid at " + fixed(spacing, 2) + " m spacing");
  }

  const double span_e = extent.east - extent.west, span_n = extent.north - extent.south;
  const auto columns = static_cast<long long>(std::floor(span_e / spacing + 1e-9)) + 1;
  const auto rows = static_cast<long long>(std::floor(span_n / spacing + 1e-9)) + 1;
  if (columns < 2 || rows < 2) fail("the extent is smaller than one spacing");
  if (columns * rows > 40'000'000LL)
    fail("the extent at " + fixed(spacing, 2) + " m spacing needs " +
         std::to_string(columns * rows) + " grid nodes (more than 40 M): raise `spacing`");
  const int C = static_cast<int>(columns), R = static_cast<int>(rows);

  // The lattice: nodes every `step`, the last row and column included.
  const int step = request.lattice > 0 ? request.lattice
                                       : std::max(1, static_cast<int>(std::floor(256.0 / spacing)));
  const int lc = (C - 1 + step - 1) / step + 1, lr = (R - 1 + step - 1) / step + 1;
  auto lattice_index = [&](int a, int count) { return std::min(a * step, count - 1); };
  const std::size_t lattice_count = static_cast<std::size_t>(lc) * static_cast<std::size_t>(lr);
  auto drop = [](double e, double n) { return (e * e + n * n) / (2.0 * 6371000.0); };
  std::vector<LatticeNode> lattice(lattice_count);
  {
    std::vector<double> x(2 * lattice_count), y(2 * lattice_count), z(lattice_count, 0.0);
    std::vector<double> glon(lattice_count), glat(lattice_count);
    for (int b = 0; b < lr; ++b)
      for (int a = 0; a < lc; ++a) {
        const std::size_t k = static_cast<std::size_t>(b) * lc + a;
        const double e = extent.west + lattice_index(a, C) * spacing;
        const double n = extent.south + lattice_index(b, R) * spacing;
        for (int level = 0; level < 2; ++level) {
          double lat, lon, h;
          enu.Reverse(e, n, level * probe, lat, lon, h);
          x[2 * k + level] = lon;
          y[2 * k + level] = lat;
          // Less a sphere's drop, which bilinear interpolation would miss by 1 mm at 250 m.
          (level ? lattice[k].h1 : lattice[k].h0) = h - drop(e, n);
          if (level == 0) {
            glon[k] = lon;
            glat[k] = lat;
          }
        }
      }
    if (geoid && !geoid->at(lattice_count, glon.data(), glat.data(), z.data()))
      fail("PROJ failed to find the geoid's height under the extent");
    std::vector<int> ok(x.size(), 0);
    to_raster->Transform(static_cast<int>(x.size()), x.data(), y.data(), nullptr, ok.data());
    for (std::size_t k = 0; k < lattice_count; ++k) {
      LatticeNode& l = lattice[k];
      auto pixel = [&](std::size_t i, double& px, double& py) {
        if (!ok[i]) {
          px = py = std::nan("");
          return;
        }
        px = inv[0] + inv[1] * x[i] + inv[2] * y[i];
        py = inv[3] + inv[4] * x[i] + inv[5] * y[i];
      };
      pixel(2 * k, l.px0, l.py0);
      pixel(2 * k + 1, l.px1, l.py1);
      l.undulation = z[k];
    }
  }

  // The raster window the grid needs (the probe height included), two pixels of margin.
  double wx0 = 1e300, wx1 = -1e300, wy0 = 1e300, wy1 = -1e300;
  for (const LatticeNode& l : lattice)
    for (const auto& [px, py] : {std::pair{l.px0, l.py0}, std::pair{l.px1, l.py1}})
      if (std::isfinite(px) && std::isfinite(py)) {
        wx0 = std::min(wx0, px);
        wx1 = std::max(wx1, px);
        wy0 = std::min(wy0, py);
        wy1 = std::max(wy1, py);
      }
  const int x0 = static_cast<int>(std::clamp(std::floor(wx0) - 2, 0.0, width - 1.0));
  const int x1 = static_cast<int>(std::clamp(std::ceil(wx1) + 2, 0.0, width - 1.0));
  const int y0 = static_cast<int>(std::clamp(std::floor(wy0) - 2, 0.0, height - 1.0));
  const int y1 = static_cast<int>(std::clamp(std::ceil(wy1) + 2, 0.0, height - 1.0));
  const bool window_ok = wx0 <= wx1 && x0 < x1 && y0 < y1;
  const int ww = window_ok ? x1 - x0 + 1 : 0, wh = window_ok ? y1 - y0 + 1 : 0;
  if (static_cast<double>(ww) * wh > 400e6)
    fail("the extent needs " + std::to_string(static_cast<long long>(ww) * wh) +
         " pixels (more than 400 M): resample the DEM first (gdalwarp -tr)");
  std::vector<float> pixels(static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh));
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  if (window_ok && band->RasterIO(GF_Read, x0, y0, ww, wh, pixels.data(), ww, wh, GDT_Float32, 0, 0,
                                  nullptr) != CE_None)
    fail("cannot read its heights" + QuietGdal::last());
  const auto nodata_f = static_cast<float>(nodata);

  Grid grid;
  grid.file = request.file;
  HeightField& f = grid.field;
  f.west = extent.west;
  f.south = extent.south;
  f.spacing = spacing;
  f.columns = C;
  f.rows = R;
  f.heights.assign(static_cast<std::size_t>(C) * static_cast<std::size_t>(R), 0.0);

  // Which ENU side (0 west, 1 east, 2 south, 3 north) each raster edge faces: the
  // direction of increasing column and row at the raster's centre.
  bool missing[4] = {false, false, false, false};
  int side_of_left = 0, side_of_right = 1, side_of_top = 3, side_of_bottom = 2;
  {
    double e0 = 0.0, n0 = 0.0, e1 = 0.0, n1 = 0.0, e2 = 0.0, n2 = 0.0;
    if (pixel_to_enu(width / 2.0, height / 2.0, e0, n0) &&
        pixel_to_enu(width / 2.0 + 1, height / 2.0, e1, n1) &&
        pixel_to_enu(width / 2.0, height / 2.0 + 1, e2, n2)) {
      auto facing = [](double de, double dn) {
        return std::abs(de) >= std::abs(dn) ? (de > 0 ? 1 : 0) : (dn > 0 ? 3 : 2);
      };
      side_of_right = facing(e1 - e0, n1 - n0);
      side_of_left = side_of_right ^ 1;
      side_of_bottom = facing(e2 - e0, n2 - n0);
      side_of_top = side_of_bottom ^ 1;
    }
  }
  long long uncovered = 0, holes = 0;
  int hole_px = 0, hole_py = 0;
  double hole_e = 0, hole_n = 0;
  // Bilinear between pixel centres; false outside the raster's area (pixel positions
  // [0, width] x [0, height]); `hole` set when a pixel it weighs is no-data.
  auto sample = [&](double px, double py, double& value, bool& hole, int& bx, int& by) {
    if (!(px >= -1e-9 && px <= width + 1e-9 && py >= -1e-9 && py <= height + 1e-9)) return false;
    const double cx = std::clamp(px - 0.5, 0.0, width - 1.0) - x0;
    const double cy = std::clamp(py - 0.5, 0.0, height - 1.0) - y0;
    if (!(cx >= 0 && cy >= 0 && cx <= ww - 1 && cy <= wh - 1)) return false;
    const int i = std::min(static_cast<int>(cx), ww - 2),
              j = std::min(static_cast<int>(cy), wh - 2);
    const double u = cx - i, v = cy - j;
    const double w[4] = {(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
    const int di[4] = {0, 1, 0, 1}, dj[4] = {0, 0, 1, 1};
    value = 0.0;
    for (int q = 0; q < 4; ++q) {
      if (w[q] <= 0.0) continue;
      const float p = pixels[static_cast<std::size_t>(j + dj[q]) * ww + (i + di[q])];
      if ((has_nodata && p == nodata_f) || !std::isfinite(p)) {
        hole = true;
        bx = x0 + i + di[q];
        by = y0 + j + dj[q];
        return true;
      }
      value += w[q] * p;
    }
    return true;
  };

  for (int j = 0; j < R; ++j) {
    const int b = std::min(j / step, lr - 2);
    const int jb0 = lattice_index(b, R), jb1 = lattice_index(b + 1, R);
    const double tv = jb1 > jb0 ? static_cast<double>(j - jb0) / (jb1 - jb0) : 0.0;
    for (int i = 0; i < C; ++i) {
      const int a = std::min(i / step, lc - 2);
      const int ia0 = lattice_index(a, C), ia1 = lattice_index(a + 1, C);
      const double tu = ia1 > ia0 ? static_cast<double>(i - ia0) / (ia1 - ia0) : 0.0;
      const LatticeNode& l00 = lattice[static_cast<std::size_t>(b) * lc + a];
      const LatticeNode& l10 = lattice[static_cast<std::size_t>(b) * lc + a + 1];
      const LatticeNode& l01 = lattice[static_cast<std::size_t>(b + 1) * lc + a];
      const LatticeNode& l11 = lattice[static_cast<std::size_t>(b + 1) * lc + a + 1];
      auto mix = [&](double LatticeNode::*m) {
        return (1 - tv) * ((1 - tu) * l00.*m + tu * l10.*m) +
               tv * ((1 - tu) * l01.*m + tu * l11.*m);
      };
      const double px0 = mix(&LatticeNode::px0), py0 = mix(&LatticeNode::py0);
      const double dpx = (mix(&LatticeNode::px1) - px0) / probe;
      const double dpy = (mix(&LatticeNode::py1) - py0) / probe;
      const double e = extent.west + i * spacing, n = extent.south + j * spacing;
      const double h0 = mix(&LatticeNode::h0) + drop(e, n);
      const double dh = (mix(&LatticeNode::h1) + drop(e, n) - h0) / probe;
      const double undulation = mix(&LatticeNode::undulation);
      double u = 0.0;
      bool covered = true, hole = false;
      int bx = 0, by = 0;
      double px = px0, py = py0;
      for (int iteration = 0; iteration < 3 && covered && !hole; ++iteration) {
        double value = 0.0;
        px = px0 + dpx * u;
        py = py0 + dpy * u;
        covered = sample(px, py, value, hole, bx, by);
        if (covered && !hole) u = (value + undulation - h0) / dh;
      }
      if (!covered) {
        ++uncovered;
        // The raster edges the node lies beyond, named as the ENU sides they face.
        if (!(px >= 0)) missing[side_of_left] = true;
        if (!(px <= width)) missing[side_of_right] = true;
        if (!(py >= 0)) missing[side_of_top] = true;
        if (!(py <= height)) missing[side_of_bottom] = true;
      } else if (hole) {
        if (holes++ == 0) {
          hole_px = bx;
          hole_py = by;
          hole_e = extent.west + i * spacing;
          hole_n = extent.south + j * spacing;
        }
      }
      f.heights[static_cast<std::size_t>(j) * C + i] = u;
    }
  }
  if (uncovered > 0) {
    std::string sides;
    const char* names[4] = {"west", "east", "south", "north"};
    for (int q = 0; q < 4; ++q)
      if (missing[q]) sides += std::string(sides.empty() ? "" : ", ") + names[q];
    fail("does not cover the terrain's extent (west " + fixed(extent.west, 1) + ", east " +
         fixed(extent.east, 1) + ", south " + fixed(extent.south, 1) + ", north " +
         fixed(extent.north, 1) + " m): " + std::to_string(uncovered) + " grid nodes outside it" +
         (sides.empty()
              ? std::string()
              : ", on the " + sides + " side" + (sides.find(',') != std::string::npos ? "s" : "")));
  }
  if (holes > 0)
    fail("no-data height at pixel (column " + std::to_string(hole_px) + ", row " +
         std::to_string(hole_py) + ") under the terrain at east " + fixed(hole_e, 1) +
         " m, north " + fixed(hole_n, 1) + " m (" + std::to_string(holes) +
         " grid nodes touch no-data): fill the DEM (gdal_fillnodata.py) or crop `extent`");
  if (info) {
    info->driver = driver;
    info->vertical = vertical;
    info->lattice = step;
    info->raster_columns = width;
    info->raster_rows = height;
  }
  return grid;
}

Grid read_dem_terrain(const TomlTable& terrain, const Geodetic& origin, DemInfo* info) {
  DemRequest request;
  const std::filesystem::path p(terrain.string("dem"));
  request.file = p.is_absolute() ? p : terrain.file().parent_path() / p;
  request.where = terrain.location("dem");
  if (terrain.has("vertical")) {
    request.vertical = terrain.string("vertical");
    request.vertical_where = terrain.location("vertical");
    if (request.vertical != "egm96" && request.vertical != "egm2008" &&
        request.vertical != "ellipsoid")
      terrain.fail("vertical", "must be \"egm96\", \"egm2008\" or \"ellipsoid\"");
  }
  if (const std::optional<TomlTable> e = terrain.optional_table("extent")) {
    EnuRectangle r;
    r.west = e->number("west");
    r.east = e->number("east");
    r.south = e->number("south");
    r.north = e->number("north");
    e->finish();
    if (!(r.east > r.west)) e->fail("east", "must be greater than west");
    if (!(r.north > r.south)) e->fail("north", "must be greater than south");
    if (std::max({std::abs(r.west), std::abs(r.east), std::abs(r.south), std::abs(r.north)}) >
        500000.0)
      e->fail("west", "the extent reaches more than 500 km from the origin");
    request.extent = r;
  }
  request.spacing = terrain.number_or("spacing", 0.0, {0.01, 100000.0});
  request.lattice = static_cast<int>(terrain.integer_or("lattice", 0, {1.0, 4096.0}));
  return load_dem(request, origin, info);
}

}  // namespace aeoss
