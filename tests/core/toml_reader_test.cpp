#include "core/toml_reader.hpp"

#include <algorithm>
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

namespace {

/// A document of n `[[object]]` blocks after a `[scene]` table, with what makes cutting
/// it hard: a multi-line string and a multi-line array holding lines that look like
/// headers, CRLF line ends, dotted keys, sub-tables and arrays of tables under an
/// object, and root tables named again after some objects. `headers` receives where
/// each real `[[object]]` line starts.
std::string hard_document(int n, std::vector<std::size_t>& headers) {
  std::string t = "# scene\n[scene]\nname = \"s\"\n\n";
  for (int i = 0; i < n; ++i) {
    const std::string eol = i % 11 == 3 ? "\r\n" : "\n";
    headers.push_back(t.size());
    t += "[[object]]  # block " + std::to_string(i) + eol;
    t += "name = \"o" + std::to_string(i) + "\"" + eol;
    t += "tones.roof = { a = 1 }" + eol + "tones.walls = { a = 2 }" + eol;
    if (i % 7 == 2)
      t += "note = '''" + eol + "[[object]]" + eol + "name = \"fake\"" + eol + "'''" + eol;
    if (i % 7 == 4)
      t += "note = \"\"\"" + eol + "a\\\"\"\"" + eol + "[[object]]" + eol + "\"\"\"" + eol;
    if (i % 5 == 1) t += "list = [" + eol + "  [1, 2]," + eol + "[[3]]," + eol + "]" + eol;
    t += "[object.at]" + eol + "east = " + std::to_string(i) + eol;
    t += "[[object.part]]" + eol + "n = 1" + eol;
    if (i == 20) t += "[extra]\nvalue = 1\n";
    if (i == 33) t += "[scene.more]\nvalue = 2\n";
  }
  return t;
}

int line_of(const std::string& text, std::size_t at) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

}  // namespace

TEST_CASE("a large document is cut only at real top-level headers", "[toml]") {
  std::vector<std::size_t> headers;
  const std::string text = hard_document(60, headers);
  const auto starts = toml_piece_starts(text, 64);
  CHECK(starts.size() > 20);
  for (std::size_t s : starts) {
    INFO("cut at line " << line_of(text, s));
    CHECK(std::find(headers.begin(), headers.end(), s) != headers.end());
  }
  // No cut between a root table named after objects and the objects before it: the
  // pieces holding `[extra]` and `[scene.more]` join the first.
  const std::size_t extra = text.find("[extra]"), more = text.find("[scene.more]");
  for (std::size_t s : starts) CHECK(s > more);
  CHECK(extra < more);
  // A text that does not scan (an unclosed array) is not cut.
  CHECK(toml_piece_starts(text + "x = [1,\n", 64).empty());
}

TEST_CASE("a document read in pieces reads as the whole, positions included", "[toml]") {
  std::vector<std::size_t> headers;
  const std::string text = hard_document(120, headers);
  const TomlTable whole = read_toml_text_in_pieces(text, "p.toml", text.size());
  const TomlTable cut = read_toml_text_in_pieces(text, "p.toml", 64);
  CHECK(whole.pieces() == 1);
  CHECK(cut.pieces() > 40);
  CHECK(cut.document_listing() == whole.document_listing());
  const auto a = whole.tables("object"), b = cut.tables("object");
  REQUIRE(a.size() == 120);
  REQUIRE(b.size() == 120);
  for (int i = 0; i < 120; ++i) {
    INFO("object " << i);
    std::string name = "o";
    name += std::to_string(i);
    std::string key = "name = \"";
    key += name;
    key += '"';
    const std::size_t name_at = text.find(key);
    CHECK(b[i].string("name") == name);
    CHECK(b[i].location("name").line == line_of(text, name_at));
    CHECK(b[i].location("name").line == a[i].location("name").line);
    CHECK(b[i].location().line == line_of(text, headers[i]));
    CHECK(b[i].table("at").number("east") == i);
    CHECK(b[i].table("at").location("east").line == a[i].table("at").location("east").line);
    CHECK(b[i].table("tones").table("walls").location("a").line ==
          a[i].table("tones").table("walls").location("a").line);
    CHECK(b[i].tables("part").size() == 1);
    CHECK(b[i].has("note") == a[i].has("note"));
    if (a[i].has("note")) CHECK(b[i].string("note") == a[i].string("note"));
    CHECK(b[i].has("list") == a[i].has("list"));
  }
  CHECK(cut.table("extra").number("value") == 1);
  CHECK(cut.table("scene").table("more").number("value") == 2);
  CHECK(cut.location("object").line == whole.location("object").line);
  // An unknown key in a late piece is named at its own line.
  const TomlTable again = read_toml_text_in_pieces(text, "p.toml", 64);
  const auto late = again.tables("object")[117];
  late.string("name");
  late.table("at");
  late.tables("part");
  CHECK(error_of([&] { late.finish(); }) ==
        "p.toml:" + std::to_string(line_of(text, text.find("tones.roof", headers[117]))) +
            ":1: object[118].tones: unknown key");
}

TEST_CASE("malformed or conflicting pieces report what the whole document reports", "[toml]") {
  std::vector<std::size_t> headers;
  const std::string text = hard_document(80, headers);
  auto both = [](const std::string& t) {
    const std::string whole = error_of([&] { read_toml_text_in_pieces(t, "p.toml", t.size()); });
    const std::string cut = error_of([&] { read_toml_text_in_pieces(t, "p.toml", 64); });
    CHECK(whole == cut);
    return cut;
  };
  // A malformed value in a late piece.
  std::string bad = text;
  bad.insert(headers[70], "oops = [1,,]\n");
  CHECK(both(bad).rfind("p.toml:" + std::to_string(line_of(bad, headers[70])) + ":", 0) == 0);
  // A root table defined twice, once after many objects.
  CHECK(both(text + "[extra]\nvalue = 3\n").find("malformed TOML") != std::string::npos);
  // An inline array of tables, appended to by `[[object]]` headers far below it.
  std::string pad;
  for (int i = 0; i < 40; ++i) pad += "# " + std::string(60, '-') + "\n";
  CHECK(both("object = [{ name = \"x\" }]\n" + pad + text.substr(headers[40]))
            .find("malformed TOML") != std::string::npos);
  // A root key that is not a table, named by a later `[[key]]`.
  CHECK(both("part = 1\n" + pad + text.substr(headers[0]) + pad + "[[part]]\nn = 2\n")
            .find("malformed TOML") != std::string::npos);
}
