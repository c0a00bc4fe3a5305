// libFuzzer target: the scene reader with the model book (`compile_scene_report`). The
// input is scene.toml; beside it lie the companions of tests/fuzz/data/ (a height grid
// and its class grid, a small GeoTIFF DEM, footprints, OBJ and glTF meshes), so a scene
// may name any of them.
#include "fuzz_scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aeoss::fuzz::compile_scene_text(aeoss::fuzz::as_text(data, size));
  return 0;
}
