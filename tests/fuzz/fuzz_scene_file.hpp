#pragma once
/// Shared by the targets that reach a reader through a whole scene (scene, dem,
/// footprints, mesh): the input is written into the scratch folder beside the
/// companions, and a scene file that names it is compiled as `aeoss compile` does.
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "scene/scene.hpp"

namespace aeoss::fuzz {

/// Writes `scene_toml` as scene.toml into the scratch folder beside the companions and
/// compiles it, under the oracle of `expect_input_error_or_success`.
inline void compile_scene_text(std::string_view scene_toml) {
  copy_companions();
  const auto file = write_file("scene.toml", scene_toml);
  expect_input_error_or_success([&] { (void)compile_scene_report(file); });
}

/// Writes `input` as `name`, then compiles `scene_toml` (which names it), and removes the
/// input again so that the next run does not see it.
inline void compile_scene_naming(const std::string& name, std::string_view input,
                                 const std::string& scene_toml) {
  copy_companions();
  write_file(name, input);
  compile_scene_text(scene_toml);
  std::error_code ec;
  std::filesystem::remove(scratch() / name, ec);
}

}  // namespace aeoss::fuzz
