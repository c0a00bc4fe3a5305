#pragma once
/// `aeoss compile SCENE [--json]`: compile an environment and print its summary —
/// objects, faces, vertices, clusters, separating planes, terrain reduction, what the
/// compiler changed and its warnings. A bad scene is an `InputError` (exit 3); nothing
/// is written but the summary on standard output.
#include <filesystem>
#include <string>

#include "scene/scene.hpp"

namespace CLI {
class App;
}

namespace aeoss {

struct CompileOptions {
  std::filesystem::path scene;
  bool json = false;
};

void setup_compile(CLI::App& app, CompileOptions& options);
/// Compiles and prints; returns the summary text printed.
std::string run_compile(const CompileOptions& options);

/// The summary of a compiled scene, as text or as JSON.
std::string compile_summary(const CompiledScene& scene, bool json);

}  // namespace aeoss
