#pragma once
/// Terrain from an elevation model: any raster GDAL opens (GeoTIFF, DTED `.dt0/.dt1/.dt2`,
/// SRTM `.hgt`, a VRT mosaic of tiles, ...), in any coordinate reference system GDAL/PROJ
/// knows (geographic degrees, UTM, a national grid), sampled onto the scene's regular
/// east-north-up grid. The result is the same `Grid` an ESRI ASCII grid gives, so the rest
/// of the Object Compiler is unchanged.
///
/// Scene keys (in `[terrain]`, instead of `grid`):
///
///     dem      = "ground.tif"      # path relative to the scene file
///     vertical = "egm96"           # what the DEM's heights are above: "egm96", "egm2008"
///                                  # or "ellipsoid" (WGS84). Default: the raster's own
///                                  # vertical CRS when it names EGM96 or EGM2008; else
///                                  # "egm96" for DTED and SRTM (their specification);
///                                  # else "ellipsoid".
///     extent   = { west = -5000.0, east = 5000.0, south = -4000.0, north = 4000.0 }
///                                  # ENU metres about the origin (default: the largest
///                                  # rectangle the DEM covers, see below)
///     spacing  = 30.0              # grid spacing, metres (default: the DEM's pixel size at
///                                  # the origin, the finer of its two axes, to 0.01 m)
///
/// Placement. A grid node (east, north) is a vertical line of the ENU frame. Its height
/// is where that line meets the DEM's surface: the node's point at ENU height u is taken
/// to geodetic latitude, longitude and ellipsoidal height (GeographicLib `LocalCartesian`),
/// the latitude and longitude to the raster's CRS through PROJ (OGR), and to a pixel
/// position through the raster's geotransform; the DEM is sampled there (bilinear between
/// pixel centres, clamped to the edge pixels' centres within the raster's area), made
/// ellipsoidal (+ the geoid undulation, PROJ with proj-data's grids), and u is solved by
/// three fixed-point steps (the ENU vertical leans away from the ellipsoid normal by
/// distance / earth radius: 11 m across at 1000 m of height 70 km out). The stored height
/// is u: metres above the origin's height along the ENU up axis, so points far out sit
/// below the origin's tangent plane by the earth's curvature, as they do in the ENU frame.
/// The mapping node -> pixel position, geodetic height and undulation is computed exactly
/// on a lattice every `lattice` nodes (default: every 256 m or less) at two heights and
/// interpolated in between; `lattice = 1` computes every node exactly.
///
/// Vertical datum. Debian's proj-data ships the EGM96 grid (`egm96_15.gtx`) but not
/// EGM2008 (`us_nga_egm08_25.tif`): `vertical = "egm2008"` is then an error naming the
/// missing grid, never a silent zero undulation.
///
/// Horizontal datum. The raster's CRS goes to WGS84 by PROJ's accurate transformation.
/// Where PROJ has none (a CRS on a datum it knows no shift for), its ballpark one is used,
/// which takes the two datums as the same and can put the terrain hundreds of metres
/// off: that is a warning at `dem` (`DemInfo::warnings`, the compile report's warnings).
///
/// Errors (`InputError` at the `dem` key, naming the DEM file): a file GDAL cannot open as
/// a raster (missing, truncated, not a raster), no georeferencing or no CRS, a CRS that
/// PROJ cannot take to WGS84, an extent the DEM does not cover (naming the missing sides),
/// and no-data heights under the extent (naming the pixel, its position and the count):
/// the terrain needs every height, so a DEM with holes is filled first (for example with
/// `gdal_fillnodata.py`) or the extent cropped to avoid them. A grid over 40 M nodes is an
/// error naming the spacing.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/toml_reader.hpp"
#include "scene/terrain.hpp"

namespace aeoss {

/// An ENU rectangle, metres about the scene origin.
struct EnuRectangle {
  double west = 0.0, east = 0.0, south = 0.0, north = 0.0;
};

struct DemRequest {
  std::filesystem::path file;
  SourceLocation where;  ///< the `dem` key: errors about the file name it
  std::string vertical;  ///< "", "egm96", "egm2008", "ellipsoid"
  SourceLocation vertical_where;
  std::optional<EnuRectangle> extent;
  double spacing = 0.0;  ///< metres; 0: the DEM's pixel size at the origin
  int lattice = 0;       ///< nodes between exactly computed nodes; 0: automatic
};

/// What was read, for reports and tests.
struct DemInfo {
  std::string driver;    ///< GDAL driver short name ("GTiff", "DTED", "SRTMHGT", "VRT", ...)
  std::string vertical;  ///< the vertical reference used
  int lattice = 0;       ///< the lattice step used
  int raster_columns = 0, raster_rows = 0;  ///< the whole raster
  std::vector<std::string> warnings;        ///< what loads but may be off (`file:line:column: ...`)
};

/// Samples the DEM onto a regular ENU grid about `origin`. Throws `InputError`.
Grid load_dem(const DemRequest& request, const Geodetic& origin, DemInfo* info = nullptr);

/// Reads `dem`, `vertical`, `extent`, `spacing` and `lattice` from a `[terrain]` table and
/// loads the DEM (the table's other keys are left to the caller).
Grid read_dem_terrain(const TomlTable& terrain, const Geodetic& origin, DemInfo* info = nullptr);

/// The geoid's height above the WGS84 ellipsoid at a point (metres), for `vertical`
/// "egm96" or "egm2008", through PROJ. Throws std::runtime_error when PROJ lacks the grid.
double geoid_undulation(const std::string& vertical, double lat, double lon);

}  // namespace aeoss
