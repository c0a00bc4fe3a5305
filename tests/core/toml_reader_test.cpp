#include "core/toml_reader.hpp"

#include <catch2/catch.hpp>

using namespace aeoss;

namespace {
/// The error text a parse-and-read gives, or "" if it succeeds.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("unknown keys are errors with their location", "[toml]") {
  const TomlTable root = read_toml_text("[scene]\nname = \"x\"\nnmae = \"y\"\n", "s.toml");
  const TomlTable scene = root.table("scene");
  CHECK(scene.string("name") == "x");
  CHECK(error_of([&] { scene.finish(); }) == "s.toml:3:1: scene.nmae: unknown key");
}

TEST_CASE("a missing required key names the table and key", "[toml]") {
  const TomlTable root = read_toml_text("[scene]\nname = \"x\"\n", "s.toml");
  const TomlTable scene = root.table("scene");
  CHECK(error_of([&] { scene.number("origin"); }) ==
        "s.toml:1:1: scene.origin: required key is missing");
}

TEST_CASE("values out of range name the value's position", "[toml]") {
  const TomlTable root = read_toml_text("a = 1\nlat = 91.5\n", "w.toml");
  CHECK(error_of([&] {
          root.number("lat", {-90, 90});
        }) == "w.toml:2:7: lat: value 91.5 is out of range: must be between -90 and 90");
  CHECK(error_of([&] { root.number("a", positive); }).empty());
  CHECK(error_of([&] { root.string("a"); }) ==
        "w.toml:1:5: a: expected a string, found an integer");
}

TEST_CASE("malformed TOML and missing files are input errors", "[toml]") {
  const std::string malformed = error_of([] { read_toml_text("a = [1, 2\n", "m.toml"); });
  CHECK(malformed.rfind("m.toml:", 0) == 0);
  CHECK(malformed.find("malformed TOML") != std::string::npos);
  CHECK(error_of([] { read_toml_file("/nonexistent/x.toml"); }) ==
        "/nonexistent/x.toml: cannot open file");
}

TEST_CASE("reads nested tables and arrays of tables with dotted paths", "[toml]") {
  const TomlTable root =
      read_toml_text("[[w]]\nt = 1\n[[w]]\nt = 2\nq = { r = [1, 2.5] }\n", "a.toml");
  const auto ws = root.tables("w");
  REQUIRE(ws.size() == 2);
  CHECK(ws[1].number("t") == 2.0);
  CHECK(ws[1].table("q").number_array("r") == std::vector<double>{1.0, 2.5});
  CHECK(ws[1].path("t") == "w[2].t");
  CHECK(error_of([&] {
          ws[1].table("q").number_array("r", {0, 2});
        }) == "a.toml:5:15: w[2].q.r[1]: value 2.5 is out of range: must be between 0 and 2");
}
