// libFuzzer target: the scene reader with the model book (`compile_scene_report`). The
// input is scene.toml; beside it lie the companions of tests/fuzz/data/ (a height grid
// and its class grid, a small GeoTIFF DEM, footprints, OBJ and glTF meshes), so a scene
// may name any of them.
#include "fuzz_support.hpp"
#include "scene/scene.hpp"

namespace aeoss::fuzz {
void compile_scene_text(std::string_view scene_toml) {
  copy_companions();
  const auto file = write_file("scene.toml", scene_toml);
  expect_input_error_or_success([&] { (void)compile_scene_report(file); });
}
}  // namespace aeoss::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aeoss::fuzz::compile_scene_text(aeoss::fuzz::as_text(data, size));
  return 0;
}
