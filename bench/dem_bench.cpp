// Loading elevation models (src/scene/dem.hpp): a 10 km x 10 km UTM GeoTIFF sampled at
// 10 m (1 M grid nodes) and a 100 km x 100 km one at 30 m (11 M nodes), each written
// first with GDAL into the temporary folder (a smooth synthetic surface, Float32, tiled).
// Reports the time of `load_dem` alone (the grid as a HeightField, before any faces are
// made) and the process's peak resident memory (`peak_rss_MiB`; run one case per process
// with --benchmark_filter for each case's own peak). Named BM_load_dem/<cells>.
#include <benchmark/benchmark.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "scene/dem.hpp"

namespace {

using namespace aeoss;

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

/// A square UTM 32N GeoTIFF `size` metres wide about the point near (46.5 N, 7.5 E), in
/// `pixel`-metre pixels, written once.
std::filesystem::path dem_file(double size, double pixel) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("aeoss-dem-bench-" + std::to_string(static_cast<int>(size)) + "-" +
                     std::to_string(static_cast<int>(pixel)) + ".tif");
  if (std::filesystem::exists(path)) return path;
  GDALAllRegister();
  // 3 % wider than the extent: UTM north is 1.1 degrees off the ENU north there.
  const int n = static_cast<int>(std::ceil((size * 1.03 + 4 * pixel) / pixel));
  const double x0 = 384900.0 - n * pixel / 2, y0 = 5150700.0 + n * pixel / 2;
  const char* options[] = {"TILED=YES", nullptr};
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      path.string().c_str(), n, n, 1, GDT_Float32, const_cast<char**>(options));
  double gt[6] = {x0, pixel, 0, y0, 0, -pixel};
  ds->SetGeoTransform(gt);
  OGRSpatialReference utm;
  utm.importFromEPSG(32632);
  ds->SetSpatialRef(&utm);
  std::vector<float> row(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const double x = c * pixel, y = r * pixel;
      row[static_cast<std::size_t>(c)] = static_cast<float>(
          800.0 + 300.0 * std::sin(x / 3100.0) * std::cos(y / 2700.0) + 40.0 * std::sin(x / 410.0));
    }
    if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, r, n, 1, row.data(), n, 1, GDT_Float32, 0, 0,
                                       nullptr) != CE_None)
      throw std::runtime_error("cannot write " + path.string());
  }
  GDALClose(ds);
  return path;
}

void load(benchmark::State& state, double size, double spacing) {
  const std::filesystem::path file = dem_file(size, spacing);
  DemRequest request;
  request.file = file;
  request.where = {file.string(), 0, 0};
  request.extent = EnuRectangle{-size / 2, size / 2, -size / 2, size / 2};
  request.spacing = spacing;
  std::size_t cells = 0;
  for (auto _ : state) {
    const Grid grid = load_dem(request, {46.5, 7.5, 550.0});
    cells = grid.field.heights.size();
    benchmark::DoNotOptimize(cells);
  }
  state.counters["cells"] = static_cast<double>(cells);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK_CAPTURE(load, 1M, 10000.0, 10.0)->Name("BM_load_dem/1M")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(load, 11M, 100000.0, 30.0)
    ->Name("BM_load_dem/11M")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
