#include "core/toml_reader.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace aeoss {

class TomlDocument {
 public:
  std::filesystem::path file;
  toml::table root;
  mutable std::map<const toml::table*, std::set<std::string, std::less<>>> read;
};

namespace {

std::string describe(const Range& r) {
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi) return "between " + num(r.min) + " and " + num(r.max);
  if (lo) return (r.exclusive_min ? "greater than " : "at least ") + num(r.min);
  if (hi) return "at most " + num(r.max);
  return "a number";
}

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

}  // namespace

TomlTable::TomlTable(std::shared_ptr<const TomlDocument> doc, const toml::table* table,
                     std::string prefix)
    : doc_(std::move(doc)), table_(table), prefix_(std::move(prefix)), read_(&doc_->read[table]) {}

const std::filesystem::path& TomlTable::file() const { return doc_->file; }

std::string TomlTable::path(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  if (key.empty()) return prefix_;
  return prefix_ + "." + std::string(key);
}

SourceLocation TomlTable::location(std::string_view key) const {
  const toml::node* n = key.empty() ? static_cast<const toml::node*>(table_) : get(key);
  if (!n) n = table_;
  const auto& src = n->source();
  SourceLocation where{doc_->file.string(), static_cast<int>(src.begin.line),
                       static_cast<int>(src.begin.column)};
  if (where.line == 0 && !key.empty()) return location();  // table without position
  return where;
}

void TomlTable::fail(std::string_view key, const std::string& what) const {
  throw InputError(location(key), path(key), what);
}

const toml::node* TomlTable::get(std::string_view key) const {
  read_->insert(std::string(key));
  return table_->get(key);
}

const toml::node& TomlTable::require(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) throw InputError(location(), path(key), "required key is missing");
  return *n;
}

bool TomlTable::has(std::string_view key) const { return table_->contains(key); }

double TomlTable::checked(std::string_view key, double value, Range range) const {
  const bool below = range.exclusive_min ? value <= range.min : value < range.min;
  if (!std::isfinite(value) || below || value > range.max) {
    std::ostringstream s;
    s << "value " << value << " is out of range: must be " << describe(range);
    fail(key, s.str());
  }
  return value;
}

double TomlTable::number(std::string_view key, Range range) const {
  const toml::node& n = require(key);
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer()))
    return checked(key, *v, range);
  fail(key, "expected a number, found " + std::string(type_name(n)));
}

double TomlTable::number_or(std::string_view key, double fallback, Range range) const {
  return has(key) ? number(key, range) : (get(key), fallback);
}

long long TomlTable::integer(std::string_view key, Range range) const {
  const toml::node& n = require(key);
  if (!n.is_integer()) fail(key, "expected an integer, found " + std::string(type_name(n)));
  const auto v = *n.value<long long>();
  checked(key, static_cast<double>(v), range);
  return v;
}

long long TomlTable::integer_or(std::string_view key, long long fallback, Range range) const {
  return has(key) ? integer(key, range) : (get(key), fallback);
}

bool TomlTable::boolean(std::string_view key) const {
  const toml::node& n = require(key);
  if (!n.is_boolean()) fail(key, "expected true or false, found " + std::string(type_name(n)));
  return *n.value<bool>();
}

bool TomlTable::boolean_or(std::string_view key, bool fallback) const {
  return has(key) ? boolean(key) : (get(key), fallback);
}

std::string TomlTable::string(std::string_view key) const {
  const toml::node& n = require(key);
  if (!n.is_string()) fail(key, "expected a string, found " + std::string(type_name(n)));
  return *n.value<std::string>();
}

std::string TomlTable::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : (get(key), fallback);
}

std::vector<LocatedString> TomlTable::string_array(std::string_view key) const {
  const toml::node& n = require(key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(key, "expected an array of strings, found " + std::string(type_name(n)));
  std::vector<LocatedString> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = (*arr)[i];
    const auto& src = e.source();
    const SourceLocation where{doc_->file.string(), static_cast<int>(src.begin.line),
                               static_cast<int>(src.begin.column)};
    if (!e.is_string())
      throw InputError(where, path(std::string(key) + "[" + std::to_string(i) + "]"),
                       "expected a string, found " + std::string(type_name(e)));
    out.push_back({*e.value<std::string>(), where});
  }
  return out;
}

std::vector<double> TomlTable::number_array(std::string_view key, Range range) const {
  const toml::node& n = require(key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(key, "expected an array of numbers, found " + std::string(type_name(n)));
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& e = (*arr)[i];
    const std::string at = std::string(key) + "[" + std::to_string(i) + "]";
    if (!e.is_floating_point() && !e.is_integer()) {
      const auto& src = e.source();
      throw InputError({doc_->file.string(), static_cast<int>(src.begin.line),
                        static_cast<int>(src.begin.column)},
                       path(at), "expected a number, found " + std::string(type_name(e)));
    }
    const double v = *e.value<double>();
    const bool below = range.exclusive_min ? v <= range.min : v < range.min;
    if (below || v > range.max || !std::isfinite(v)) {
      const auto& src = e.source();
      std::ostringstream s;
      s << "value " << v << " is out of range: must be " << describe(range);
      throw InputError({doc_->file.string(), static_cast<int>(src.begin.line),
                        static_cast<int>(src.begin.column)},
                       path(at), s.str());
    }
    out.push_back(v);
  }
  return out;
}

TomlTable TomlTable::table(std::string_view key) const {
  const toml::node& n = require(key);
  const toml::table* t = n.as_table();
  if (!t) fail(key, "expected a table, found " + std::string(type_name(n)));
  return TomlTable(doc_, t, path(key));
}

std::optional<TomlTable> TomlTable::optional_table(std::string_view key) const {
  if (!has(key)) {
    get(key);
    return std::nullopt;
  }
  return table(key);
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) const {
  const toml::node* n = get(key);
  std::vector<TomlTable> out;
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr) fail(key, "expected an array of tables ([[" + std::string(key) + "]])");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table* t = (*arr)[i].as_table();
    const std::string at = path(key) + "[" + std::to_string(i + 1) + "]";
    if (!t) throw InputError(location(key), at, "expected a table");
    out.push_back(TomlTable(doc_, t, at));
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [k, v] : *table_) {
    if (!read_->contains(k.str())) {
      const auto& src = k.source();
      throw InputError({doc_->file.string(), static_cast<int>(src.begin.line),
                        static_cast<int>(src.begin.column)},
                       path(k.str()), "unknown key");
    }
  }
}

TomlTable read_toml_text(std::string_view text, const std::filesystem::path& file) {
  auto doc = std::make_shared<TomlDocument>();
  doc->file = file;
  try {
    doc->root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InputError(
        {file.string(), static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)}, "",
        "malformed TOML: " + std::string(e.description()));
  }
  const toml::table* root = &doc->root;
  return TomlTable(std::move(doc), root, "");
}

std::string read_file_text(const std::filesystem::path& file) {
  std::error_code ec;
  std::ifstream in;
  if (std::filesystem::is_regular_file(file, ec)) in.open(file, std::ios::binary);
  if (!in.is_open()) throw InputError({file.string()}, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TomlTable read_toml_file(const std::filesystem::path& file) {
  return read_toml_text(read_file_text(file), file);
}

Geodetic read_geodetic(const TomlTable& t, double highest) {
  Geodetic g;
  g.lat = t.number("lat", {-90.0, 90.0});
  g.lon = t.number("lon", {-180.0, 180.0});
  g.height = t.number("height", {-12000.0, highest});
  return g;
}

}  // namespace aeoss
