// Priority units resolved by depth: the runs of the list the view stage hands to the
// scan stage as unordered, on two catalog scenes (tests/cases/) seen by their own
// cameras — three beams in cyclic overlap, and a house sunk into a hillside.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

struct CaseView {
  Environment env;
  Camera camera;
};

/// The scene and the first frame's camera of a catalog case.
CaseView case_view(const std::string& name) {
  const FlightPath path =
      read_flight_path(test::source_dir() / "tests/cases" / name / "flight.toml");
  CaseView out{compile_scene(path.scene), {}};
  out.camera = frame_specs(path, out.env).front().camera;
  return out;
}

View view_of(const CaseView& c, bool resolve_depth) {
  ViewOptions options;
  options.resolve_depth = resolve_depth;
  return build_view(c.env, std::vector<float>(c.env.faces.size(), 100.0f), c.camera, options);
}

/// Names of the objects whose polygons a unit holds.
std::set<std::string> unit_objects(const Environment& env, const View& view,
                                   const PriorityUnit& u) {
  std::set<std::string> names;
  for (std::uint32_t p = u.first; p < u.first + u.count; ++p)
    names.insert(env.objects[view.polygons[p].object].name);
  return names;
}

std::vector<PriorityUnit> depth_units(const View& view) {
  std::vector<PriorityUnit> out;
  for (const PriorityUnit& u : view.units)
    if (u.by_depth) out.push_back(u);
  return out;
}

}  // namespace

TEST_CASE("three beams in cyclic overlap are one unit resolved by depth", "[view]") {
  const CaseView c = case_view("three-beams");
  // No plane splits one beam from the other two: the tree is a single leaf.
  REQUIRE(c.env.priority.size() == 1);
  CHECK(c.env.priority[0].is_leaf());
  CHECK(c.env.unseparated.empty());  // every pair is separable on its own

  const View view = view_of(c, true);
  const std::vector<PriorityUnit> units = depth_units(view);
  REQUIRE(units.size() == 1);
  CHECK(view.stats.depth_units == 1);
  CHECK(unit_objects(c.env, view, units[0]) ==
        std::set<std::string>{"beam-a", "beam-b", "beam-c"});  // the terrain stays apart

  const View trusted = view_of(c, false);
  CHECK(depth_units(trusted).empty());
  CHECK(trusted.polygons.size() == view.polygons.size());
}

TEST_CASE("a house sunk into a hillside is resolved by depth with the terrain", "[view]") {
  const CaseView c = case_view("sunk-building");
  const View view = view_of(c, true);
  // The house is in one unit resolved by depth, with the terrain tiles it stands in.
  int with_house = 0;
  for (const PriorityUnit& u : depth_units(view)) {
    std::set<std::string> names;
    for (const std::string& n : unit_objects(c.env, view, u)) names.insert(n.substr(0, n.find('#')));
    if (!names.count("house")) continue;
    ++with_house;
    CHECK(names == std::set<std::string>{"house", "terrain"});
  }
  CHECK(with_house == 1);
  CHECK(depth_units(view_of(c, false)).empty());
}
