// libFuzzer target: the GDAL elevation-model reader (scene/dem.cpp), through a fixed
// scene whose `[terrain] dem` names the input. The input is written as dem.vrt when it
// starts like a VRT (which may name the companion small.tif), as dem.asc (with the
// companion dem.prj, UTM zone 32N) when it starts like an ESRI grid, else as dem.tif.
#include "fuzz_scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const std::string_view bytes = fuzz::as_text(data, size);
  const char* name = bytes.starts_with("<VRT")                                  ? "dem.vrt"
                     : bytes.starts_with("ncols") || bytes.starts_with("NCOLS") ? "dem.asc"
                                                                                : "dem.tif";
  fuzz::compile_scene_naming(name, bytes, std::string(R"([scene]
name = "dem"
origin = { lat = 46.5, lon = 7.5, height = 550.0 }
[terrain]
dem = ")") + name + R"("
vertical = "egm96"
extent = { west = -1000.0, east = 1000.0, south = -1000.0, north = 1000.0 }
spacing = 100.0
tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }
)");
  return 0;
}
