// libFuzzer target: the OGR footprint and road reader (scene/footprints.cpp), through a
// fixed scene whose `[[buildings]] source` names the input: town.osm.pbf when the input
// starts as an OSM PBF file does (a blob header of type "OSMHeader" after its 4-byte
// length), town.osm when it starts with '<', else town.geojson.
#include "fuzz_scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const std::string_view bytes = fuzz::as_text(data, size);
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  const char* name = "town.geojson";
  if (bytes.size() >= 15 && bytes.substr(4, 11) == "\x0a\x09OSMHeader")
    name = "town.osm.pbf";
  else if (first != std::string_view::npos && bytes[first] == '<')
    name = "town.osm";
  fuzz::compile_scene_naming(name, bytes, std::string(R"([scene]
name = "footprints"
origin = { lat = 46.5, lon = 7.5, height = 550.0 }
[terrain]
size = { east = 8000.0, north = 8000.0 }
tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }
[[buildings]]
source = ")") + name + R"("
storey = 3.0
default_height = 7.0
tone_table = [ { value = "industrial", roof = { day_bright = 235, day_dark = 170, night_bright = 45, night_dark = 40 } } ]
road_widths = [ { highway = "primary", width = 10.0 } ]
)");
  return 0;
}
