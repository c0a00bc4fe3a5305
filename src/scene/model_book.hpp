#pragma once
/// The model book: parametric models a scene names by `model = "..."`. Each page reads
/// its own parameters from the object's table and appends its faces through
/// `SolidBuilder`. One page is one file in `models/` and one line in `model_book.cpp`;
/// each page's parameters, units, defaults and tone groups are documented at the top of
/// its file and in docs/model-book.md.
///
/// Tone groups: every page names its face groups (`roof`, `walls`, ...) and gives each
/// a default four-tone set; `tones.<group> = { day_bright, day_dark, night_bright,
/// night_dark }` in the object overrides it.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/environment.hpp"
#include "core/toml_reader.hpp"
#include "scene/solid_builder.hpp"

namespace aeoss {

/// How far from the scene's origin an object's `at` may lie (east and north, metres), and
/// a page's local points from `at`: 10 000 km, as far as the largest terrain reaches
/// (`terrain.size` at most 2e7 m a side; tests/cases/far-from-origin stands at 3000 km).
inline constexpr Range object_reach{-1.0e7, 1.0e7};

/// Placement of an object: its local x runs along the heading (length), y to the left
/// (width), z up; the local origin sits at `at` (on the terrain plus the object's
/// `height`).
struct Placement {
  dvec3 at{0.0};                         ///< ENU metres of the local origin
  double heading = 0.0;                  ///< degrees clockwise from north
  const HeightField* terrain = nullptr;  ///< for models that follow the ground (roads)
  /// ENU position of a point given in the object's local frame.
  [[nodiscard]] dvec3 to_enu(const dvec3& local) const;
  /// ENU direction of a direction given in the object's local frame.
  [[nodiscard]] dvec3 direction(const dvec3& local) const;
  /// Terrain height (ENU up) under an ENU point; 0 on flat ground.
  [[nodiscard]] double ground(const dvec3& enu) const;
};

struct ModelPage {
  std::string_view name;
  std::string_view summary;
  Layer layer;
  /// Reads `object`'s parameters (size, tones) and adds the faces.
  std::function<void(const TomlTable& object, const Placement& place, SolidBuilder& out)> build;
};

/// All pages, in the order documented.
const std::vector<ModelPage>& model_book();
/// The page of that name, or nullptr.
const ModelPage* find_model(std::string_view name);

/// Reads a `{ day_bright, day_dark, night_bright, night_dark }` table (0–255 each).
FourTones read_tones(const TomlTable& table);
/// Reads `tones.<group>` of an object (required).
FourTones read_tone_group(const TomlTable& object, std::string_view group);
/// Reads `tones.<group>` of an object, or `fallback` when it is absent.
FourTones read_tone_group_or(const TomlTable& object, std::string_view group,
                             const FourTones& fallback);
/// Checks that `tones` has no group other than those read.
void finish_tones(const TomlTable& object);

}  // namespace aeoss
