// libFuzzer target: the Assimp mesh page (scene/models/mesh.cpp), through a fixed scene
// with one `mesh` object whose `file` names the input: model.gltf when it starts with
// '{', model.glb when it starts with "glTF", else model.obj (beside the companion
// tank.mtl).
#include "fuzz_scene_file.hpp"

// Assimp 5.2 (Debian 12) leaks the meshes its OBJ importer had built when it rejects a
// file part-way ("OBJ: vertex index out of range": regressions/mesh/assimp-obj-leak);
// the error still reaches the user as one located line and `aeoss` exits. Third-party
// code; suppressed here so that the target can keep fuzzing for our own findings.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const std::string_view bytes = fuzz::as_text(data, size);
  const char* name = bytes.starts_with("{")      ? "model.gltf"
                     : bytes.starts_with("glTF") ? "model.glb"
                                                 : "model.obj";
  fuzz::compile_scene_naming(name, bytes, std::string(R"([scene]
name = "mesh"
origin = { lat = 46.5, lon = 7.5, height = 550.0 }
[terrain]
size = { east = 2000.0, north = 2000.0 }
tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }
[[object]]
model = "mesh"
name = "m"
file = ")") + name + R"("
at = { east = 10.0, north = -20.0 }
heading = 10.0
)");
  return 0;
}
