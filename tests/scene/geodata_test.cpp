// Real-data readers: elevation models through GDAL (dem.hpp), footprints through OGR
// (footprints.hpp) and meshes through Assimp (models/mesh.cpp). Positions are checked
// against PROJ (OGR transforms and the gdaltransform program) and GeographicLib, heights
// against known values; bad files give one located error or a warning per feature.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "../test_util.hpp"
#include "scene/dem.hpp"
#include "scene/scene.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

const std::filesystem::path valley = source_dir() / "terrain" / "valley-town";
// The DTED and SRTM tiles of valley-town, made by the ctest fixture scene.valley_tiles.
const std::filesystem::path valley_tiles = AEOSS_VALLEY_TILES;
const Geodetic valley_origin{46.5, 7.5, 550.0};

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe);
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  REQUIRE(pclose(pipe) == 0);
  return out;
}

/// A one-band Float32 GeoTIFF: `h(x, y)` at pixel centres of a north-up grid whose
/// top-left corner is (x0, y0) in `srs`.
void write_geotiff(const std::filesystem::path& p, const char* srs, double x0, double y0,
                   double pixel, int w, int h, const std::function<double(double, double)>& f,
                   std::optional<double> nodata = std::nullopt) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = driver->Create(p.string().c_str(), w, h, 1, GDT_Float32, nullptr);
  REQUIRE(ds);
  double gt[6] = {x0, pixel, 0.0, y0, 0.0, -pixel};
  ds->SetGeoTransform(gt);
  if (srs) {
    OGRSpatialReference s;
    s.SetFromUserInput(srs);
    ds->SetSpatialRef(&s);
  }
  std::vector<float> v(static_cast<std::size_t>(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      v[static_cast<std::size_t>(r) * w + c] =
          static_cast<float>(f(x0 + (c + 0.5) * pixel, y0 - (r + 0.5) * pixel));
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (nodata) band->SetNoDataValue(*nodata);
  REQUIRE(band->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0, nullptr) ==
          CE_None);
  GDALClose(ds);
}

DemRequest request(const std::filesystem::path& file, double half = 800.0, double spacing = 10.0) {
  DemRequest r;
  r.file = file;
  r.where = {"scene.toml", 7, 1};
  r.extent = EnuRectangle{-half, half, -half, half};
  r.spacing = spacing;
  return r;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Heights in UTM 32N: a plane, so bilinear sampling reproduces it exactly and any
// misplacement shows as a height error of slope x shift.
constexpr double X0 = 385000.0, Y0 = 5150700.0;
double plane(double x, double y) { return 600.0 + 0.05 * (x - X0) - 0.03 * (y - Y0); }

}  // namespace

TEST_CASE("a UTM GeoTIFF lands where PROJ puts its pixels", "[dem]") {
  const auto dir = scratch_dir("dem-utm");
  const auto tif = dir / "plane.tif";
  write_geotiff(tif, "EPSG:32632", X0 - 1500, Y0 + 1500, 10.0, 300, 300, plane);
  DemInfo info;
  const Grid g = load_dem(request(tif), valley_origin, &info);
  CHECK(info.driver == "GTiff");
  CHECK(info.vertical == "ellipsoid");
  REQUIRE(g.field.columns == 161);
  REQUIRE(g.field.rows == 161);

  // Every 7th node: its surface point, through GeographicLib and PROJ to UTM, must carry
  // the plane's height there (ellipsoidal).
  const GeographicLib::LocalCartesian enu(valley_origin.lat, valley_origin.lon,
                                          valley_origin.height);
  OGRSpatialReference wgs, utm;
  wgs.importFromEPSG(4326);
  utm.importFromEPSG(32632);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &utm));
  double worst = 0.0;
  for (int j = 0; j < g.field.rows; j += 7)
    for (int i = 0; i < g.field.columns; i += 7) {
      const double e = g.field.west + i * g.field.spacing, n = g.field.south + j * g.field.spacing;
      double lat, lon, h;
      enu.Reverse(e, n, g.field.heights[static_cast<std::size_t>(j) * g.field.columns + i], lat,
                  lon, h);
      double x = lon, y = lat;
      REQUIRE(ct->Transform(1, &x, &y));
      worst = std::max(worst, std::abs(h - plane(x, y)));
    }
  CHECK(worst < 2e-3);  // metres; half a pixel off would be 0.25 m

  // A pixel centre through the gdaltransform program: its ENU point is on the grid.
  const double px = X0 - 1500 + 140.5 * 10, py = Y0 + 1500 - 160.5 * 10;
  std::istringstream out(run("echo " + std::to_string(px) + " " + std::to_string(py) +
                             " | gdaltransform -s_srs EPSG:32632 -t_srs EPSG:4326"));
  double lon = 0, lat = 0;
  out >> lon >> lat;
  double e, n, u;
  enu.Forward(lat, lon, plane(px, py), e, n, u);
  CHECK(g.field.height_at(e, n) == Approx(u).margin(0.01));

  // The lattice's interpolation against every node computed exactly.
  DemRequest exact = request(tif);
  exact.lattice = 1;
  const Grid ge = load_dem(exact, valley_origin);
  double diff = 0.0;
  for (std::size_t k = 0; k < ge.field.heights.size(); ++k)
    diff = std::max(diff, std::abs(ge.field.heights[k] - g.field.heights[k]));
  CHECK(diff < 1e-3);
}

TEST_CASE("a UTM GeoTIFF and a geographic one gdalwarp made from it agree", "[dem]") {
  const auto dir = scratch_dir("dem-warp");
  const auto tif = dir / "plane.tif", geo = dir / "plane-geo.tif";
  write_geotiff(tif, "EPSG:32632", X0 - 1500, Y0 + 1500, 10.0, 300, 300, plane);
  run("gdalwarp -q -et 0 -t_srs EPSG:4326 -r bilinear -tr 0.00005 0.00005 " + tif.string() + " " +
      geo.string());
  DemInfo info;
  const Grid a = load_dem(request(tif), valley_origin);
  const Grid b = load_dem(request(geo), valley_origin, &info);
  REQUIRE(a.field.heights.size() == b.field.heights.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.field.heights.size(); ++k)
    worst = std::max(worst, std::abs(a.field.heights[k] - b.field.heights[k]));
  CHECK(worst < 0.01);  // a plane survives bilinear warping; a misplaced pixel would not
}

TEST_CASE("EGM96 heights become ellipsoidal by the geoid's undulation", "[dem]") {
  // NGA's EGM96 test point: N = -31.628 m at 38.6281550 N, 269.7791550 E.
  const double lat = 38.6281550, lon = 269.7791550 - 360.0;
  CHECK(geoid_undulation("egm96", lat, lon) == Approx(-31.628).margin(0.05));
  const auto dir = scratch_dir("dem-geoid");
  const auto tif = dir / "zero.tif";
  write_geotiff(tif, "EPSG:4326", lon - 0.05, lat + 0.05, 0.001, 100, 100,
                [](double, double) { return 0.0; });
  DemRequest r = request(tif, 300.0, 30.0);
  r.vertical = "egm96";
  const Geodetic origin{lat, lon, 0.0};
  const Grid g = load_dem(r, origin);
  CHECK(g.field.height_at(0.0, 0.0) == Approx(-31.628).margin(0.05));
  r.vertical = "ellipsoid";
  CHECK(load_dem(r, origin).field.height_at(0.0, 0.0) == Approx(0.0).margin(1e-6));
  r.vertical = "egm2008";
  r.vertical_where = {"scene.toml", 9, 12};
  const std::string e = error_of([&] { load_dem(r, origin); });
  CHECK(e.find("scene.toml:9:12") != std::string::npos);
  CHECK(e.find("us_nga_egm08_25.tif") != std::string::npos);
}

TEST_CASE("the shipped DTED, SRTM and GeoTIFF samples agree", "[dem]") {
  DemInfo dted_info, hgt_info, tif_info;
  DemRequest dted = request(valley_tiles / "N46E007.dt1", 1500.0, 30.0);
  DemRequest hgt = request(valley_tiles / "N46E007.hgt", 1500.0, 30.0);
  DemRequest tif = request(valley / "valley-utm.tif", 1500.0, 30.0);
  tif.vertical = "egm96";
  const Grid a = load_dem(dted, valley_origin, &dted_info);
  const Grid b = load_dem(hgt, valley_origin, &hgt_info);
  const Grid c = load_dem(tif, valley_origin, &tif_info);
  CHECK(dted_info.driver == "DTED");
  CHECK(dted_info.vertical == "egm96");  // DTED's default
  CHECK(hgt_info.driver == "SRTMHGT");
  CHECK(hgt_info.vertical == "egm96");
  double dh = 0.0, mean = 0.0;
  for (std::size_t k = 0; k < a.field.heights.size(); ++k) {
    dh = std::max(dh, std::abs(a.field.heights[k] - b.field.heights[k]));
    mean += std::abs(a.field.heights[k] - c.field.heights[k]) /
            static_cast<double>(a.field.heights.size());
  }
  CHECK(dh < 1e-9);  // one tile in two formats
  // 3-arc-second whole metres against 10 m float pixels of the same terrain.
  CHECK(mean < 1.5);
  // The origin: 500.5 m above EGM96 in the generator (height() at the origin's UTM
  // point), the geoid about 49.6 m above the ellipsoid there, minus the origin's 550 m.
  CHECK(c.field.height_at(0, 0) ==
        Approx(500.48 + geoid_undulation("egm96", 46.5, 7.5) - 550.0).margin(0.05));
}

TEST_CASE("bad elevation models are located errors", "[dem]") {
  const auto dir = scratch_dir("dem-bad");
  auto err = [&](const DemRequest& r) { return error_of([&] { load_dem(r, valley_origin); }); };
  auto has = [](const std::string& e, const std::string& part) {
    INFO(e);
    CHECK(e.find("scene.toml:7:1") != std::string::npos);
    CHECK(e.find(part) != std::string::npos);
  };
  // Truncated: the first 40 % of the shipped GeoTIFF.
  {
    std::ifstream in(valley / "valley-utm.tif", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir / "cut.tif", std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 5);
    has(err(request(dir / "cut.tif")), "cut.tif");
  }
  write(dir / "text.tif", "not a raster\n");
  has(err(request(dir / "text.tif")), "GDAL cannot open it as a raster");
  has(err(request(dir / "missing.tif")), "cannot open DEM file");
  // No CRS.
  write_geotiff(dir / "nocrs.tif", nullptr, X0 - 1500, Y0 + 1500, 10.0, 300, 300, plane);
  has(err(request(dir / "nocrs.tif")), "has no coordinate reference system");
  // The wrong CRS: the same numbers labelled UTM zone 33N lie 450 km away.
  write_geotiff(dir / "zone33.tif", "EPSG:32633", X0 - 1500, Y0 + 1500, 10.0, 300, 300, plane);
  has(err(request(dir / "zone33.tif")), "does not cover the terrain's extent");
  // Too small on the east: the raster ends 1000 m east of its west edge.
  write_geotiff(dir / "narrow.tif", "EPSG:32632", X0 - 1500, Y0 + 1500, 10.0, 220, 300, plane);
  const std::string narrow = err(request(dir / "narrow.tif"));
  has(narrow, "on the east side");
  CHECK(narrow.find("sides") == std::string::npos);  // only the east
  // No-data under the extent.
  write_geotiff(
      dir / "hole.tif", "EPSG:32632", X0 - 1500, Y0 + 1500, 10.0, 300, 300,
      [](double x, double y) {
        return std::hypot(x - X0 - 200, y - Y0 - 100) < 30 ? -9999.0 : plane(x, y);
      },
      -9999.0);
  has(err(request(dir / "hole.tif")), "no-data height at pixel");
}

TEST_CASE("a DEM whose CRS PROJ can only ballpark loads with a located warning", "[dem]") {
  const auto dir = scratch_dir("dem-ballpark");
  // UTM 32N on the International 1924 ellipsoid with no datum: PROJ has no accurate
  // transformation to WGS84, only its ballpark one (the datums taken as the same).
  write_geotiff(dir / "nodatum.tif", "+proj=utm +zone=32 +ellps=intl +units=m +no_defs", X0 - 1500,
                Y0 + 1500, 10.0, 300, 300, plane);
  write_geotiff(dir / "wgs84.tif", "EPSG:32632", X0 - 1500, Y0 + 1500, 10.0, 300, 300, plane);
  DemInfo ballpark, accurate;
  load_dem(request(dir / "nodatum.tif"), valley_origin, &ballpark);
  load_dem(request(dir / "wgs84.tif"), valley_origin, &accurate);
  CHECK(accurate.warnings.empty());
  REQUIRE(ballpark.warnings.size() == 1);
  const std::string& w = ballpark.warnings[0];
  INFO(w);
  CHECK(w.rfind("scene.toml:7:1: dem: ", 0) == 0);
  CHECK(w.find("nodatum.tif") != std::string::npos);
  CHECK(w.find("ballpark") != std::string::npos);
}

TEST_CASE("a scene names a DEM with located keys", "[dem]") {
  const auto dir = scratch_dir("dem-scene");
  const std::string head =
      "[scene]\nname = \"d\"\norigin = { lat = 46.5, lon = 7.5, height = 550.0 }\n[terrain]\n"
      "tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }\n"
      "dem = \"" +
      (valley_tiles / "N46E007.dt1").string() + "\"\n";
  write(dir / "good.toml", head +
                               "extent = { west = -1000.0, east = 1000.0, south = -800.0, "
                               "north = 800.0 }\nspacing = 50.0\n");
  const Environment env = compile_scene(dir / "good.toml");
  CHECK(env.terrain.columns == 41);
  CHECK(env.terrain.rows == 33);
  CHECK(env.terrain.west == -1000.0);
  write(dir / "both.toml", head + "grid = \"x.asc\"\n");
  CHECK(error_of([&] { compile_scene(dir / "both.toml"); }).find("not both") != std::string::npos);
  write(dir / "vertical.toml", head + "vertical = \"geoid\"\n");
  CHECK(error_of([&] { compile_scene(dir / "vertical.toml"); }).find("vertical.toml:7:12") !=
        std::string::npos);
  write(dir / "extent.toml",
        head + "extent = { west = 10.0, east = -10.0, south = 0.0, north = 9.0 }\n");
  CHECK(error_of([&] { compile_scene(dir / "extent.toml"); }).find("greater than west") !=
        std::string::npos);
}

TEST_CASE("a VRT mosaic of tiles reads as the raster it was cut from", "[dem]") {
  const auto dir = scratch_dir("dem-vrt");
  const std::string tif = (valley / "valley-utm.tif").string();
  // A 6 km window about the origin (pixel 220, 220 on), and its two halves.
  run("gdal_translate -q -srcwin 220 220 600 600 " + tif + " " + (dir / "whole.tif").string());
  run("gdal_translate -q -srcwin 220 220 300 600 " + tif + " " + (dir / "west.tif").string());
  run("gdal_translate -q -srcwin 520 220 300 600 " + tif + " " + (dir / "east.tif").string());
  run("gdalbuildvrt -q " + (dir / "both.vrt").string() + " " + (dir / "west.tif").string() + " " +
      (dir / "east.tif").string());
  DemInfo info;
  // The extent straddles the tiles' seam, 97 m west of the origin.
  const Grid a = load_dem(request(dir / "whole.tif", 1000.0), valley_origin);
  const Grid b = load_dem(request(dir / "both.vrt", 1000.0), valley_origin, &info);
  CHECK(info.driver == "VRT");
  CHECK(info.vertical == "ellipsoid");  // GeoTIFF tiles: no geoid by default
  REQUIRE(a.field.heights == b.field.heights);
}
