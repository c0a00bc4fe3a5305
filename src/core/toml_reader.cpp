#include "core/toml_reader.hpp"

#include <tbb/parallel_for.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <unordered_map>

namespace aeoss {

namespace {

/// A set of node addresses: one bit per 8 bytes of address space, in blocks of 64 KiB
/// made when first used. Nodes of one table lie close together, so the block of the last
/// question answers most of the next ones.
class NodeSet {
 public:
  void insert(const toml::node* n) {
    const auto a = reinterpret_cast<std::uintptr_t>(n);
    Bits& bits = block(a >> block_shift);
    const std::size_t bit = (a & block_mask) >> granule_shift;
    bits[bit / 64] |= std::uint64_t{1} << (bit % 64);
  }
  bool contains(const toml::node* n) const {
    const auto a = reinterpret_cast<std::uintptr_t>(n);
    const Bits* bits = find(a >> block_shift);
    const std::size_t bit = (a & block_mask) >> granule_shift;
    return bits && ((*bits)[bit / 64] >> (bit % 64) & 1U) != 0;
  }

 private:
  static constexpr int block_shift = 16, granule_shift = 3;
  static constexpr std::uintptr_t block_mask = (std::uintptr_t{1} << block_shift) - 1;
  using Bits = std::array<std::uint64_t, (std::size_t{1} << (block_shift - granule_shift)) / 64>;

  const Bits* find(std::uintptr_t key) const {
    if (key == last_key_) return last_;
    const auto it = blocks_.find(key);
    if (it == blocks_.end()) return nullptr;
    last_key_ = key;
    last_ = it->second.get();
    return last_;
  }
  Bits& block(std::uintptr_t key) {
    if (key == last_key_ && last_) return *last_;
    auto& made = blocks_[key];
    if (!made) made = std::make_unique<Bits>();
    last_key_ = key;
    last_ = made.get();
    return *last_;
  }

  std::unordered_map<std::uintptr_t, std::unique_ptr<Bits>> blocks_;
  mutable std::uintptr_t last_key_ = ~std::uintptr_t{0};
  mutable Bits* last_ = nullptr;
};

}  // namespace

class TomlDocument {
 public:
  std::filesystem::path file;
  toml::table root;
  /// Nodes an accessor has read (for `finish`).
  mutable NodeSet read;
  /// For a document parsed in pieces: the root-level arrays and array elements that came
  /// from a later piece, with the lines before that piece (toml++ counts from its start).
  std::unordered_map<const toml::node*, int> piece_lines;
  std::size_t pieces = 1;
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
                     std::string prefix, int line_offset)
    : doc_(std::move(doc)), table_(table), prefix_(std::move(prefix)), line_offset_(line_offset) {}

int TomlTable::lines_before(const toml::node* n) const {
  // Only the root's arrays and their elements can come from a later piece.
  if (doc_->piece_lines.empty() || table_ != &doc_->root) return line_offset_;
  const auto it = doc_->piece_lines.find(n);
  return it == doc_->piece_lines.end() ? line_offset_ : it->second;
}

SourceLocation TomlTable::where(const toml::node& n) const {
  const auto& src = n.source();
  return {doc_->file.string(), static_cast<int>(src.begin.line) + lines_before(&n),
          static_cast<int>(src.begin.column)};
}

const std::filesystem::path& TomlTable::file() const { return doc_->file; }

std::size_t TomlTable::pieces() const { return doc_->pieces; }

std::string TomlTable::document_listing() const {
  std::ostringstream out;
  auto at = [&](const toml::source_region& src, int lines) {
    out << " @" << src.begin.line + static_cast<unsigned>(lines) << ":" << src.begin.column;
  };
  std::function<void(const toml::node&, const std::string&, int)> walk =
      [&](const toml::node& n, const std::string& path, int lines) {
        if (const auto it = doc_->piece_lines.find(&n); it != doc_->piece_lines.end())
          lines = it->second;
        out << path;
        at(n.source(), lines);
        if (const toml::table* t = n.as_table()) {
          out << (t->is_inline() ? " {inline}\n" : " {}\n");
          for (const auto& [k, v] : *t) {
            out << "key " << path << "." << k.str();
            const auto it = doc_->piece_lines.find(&v);  // a key stands in its value's piece
            at(k.source(), it != doc_->piece_lines.end() ? it->second : lines);
            out << "\n";
            walk(v, path + "." + std::string(k.str()), lines);
          }
        } else if (const toml::array* a = n.as_array()) {
          out << " []\n";
          for (std::size_t i = 0; i < a->size(); ++i)
            walk((*a)[i], path + "[" + std::to_string(i) + "]", lines);
        } else {
          out << " " << type_name(n) << " ";
          n.visit([&](const auto& v) { out << v; });
          out << "\n";
        }
      };
  walk(doc_->root, "", 0);
  return out.str();
}

std::string TomlTable::path(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  if (key.empty()) return prefix_;
  return prefix_ + "." + std::string(key);
}

SourceLocation TomlTable::location(std::string_view key) const {
  const toml::node* n = key.empty() ? static_cast<const toml::node*>(table_) : get(key);
  if (!n) n = table_;
  if (n->source().begin.line == 0 && !key.empty()) return location();  // table without position
  return where(*n);
}

void TomlTable::fail(std::string_view key, const std::string& what) const {
  throw InputError(location(key), path(key), what);
}

const toml::node* TomlTable::get(std::string_view key) const {
  const toml::node* n = table_->get(key);
  if (n) doc_->read.insert(n);
  return n;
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
    const SourceLocation at = where(e);
    if (!e.is_string())
      throw InputError(at, path(std::string(key) + "[" + std::to_string(i) + "]"),
                       "expected a string, found " + std::string(type_name(e)));
    out.push_back({*e.value<std::string>(), at});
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
    if (!e.is_floating_point() && !e.is_integer())
      throw InputError(where(e), path(at), "expected a number, found " + std::string(type_name(e)));
    const double v = *e.value<double>();
    const bool below = range.exclusive_min ? v <= range.min : v < range.min;
    if (below || v > range.max || !std::isfinite(v)) {
      std::ostringstream s;
      s << "value " << v << " is out of range: must be " << describe(range);
      throw InputError(where(e), path(at), s.str());
    }
    out.push_back(v);
  }
  return out;
}

TomlTable TomlTable::table(std::string_view key) const {
  const toml::node& n = require(key);
  const toml::table* t = n.as_table();
  if (!t) fail(key, "expected a table, found " + std::string(type_name(n)));
  return TomlTable(doc_, t, path(key), lines_before(t));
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
    out.push_back(TomlTable(doc_, t, at, lines_before(t)));
  }
  return out;
}

void TomlTable::finish() const {
  for (const auto& [k, v] : *table_) {
    if (!doc_->read.contains(&v)) {
      const auto& src = k.source();
      throw InputError({doc_->file.string(), static_cast<int>(src.begin.line) + lines_before(&v),
                        static_cast<int>(src.begin.column)},
                       path(k.str()), "unknown key");
    }
  }
}

namespace {

/// A table header line at the top level of a document.
struct Header {
  std::size_t offset;      ///< where its line starts
  bool array;              ///< `[[...]]`
  std::string_view first;  ///< its first key, when bare; empty when quoted
  bool simple;             ///< `[[first]]`, one bare key
};

bool bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

/// The top-level headers of text, or nullopt where the text does not scan as TOML
/// (toml++ then parses it whole and reports what is wrong).
std::optional<std::vector<Header>> top_level_headers(std::string_view t) {
  std::vector<Header> headers;
  const std::size_t n = t.size();
  std::size_t i = 0;
  int depth = 0;  // open brackets and braces of values
  bool line_start = true;
  auto skip_blank = [&] {
    while (i < n && (t[i] == ' ' || t[i] == '\t')) ++i;
  };
  // Past a one-line string opened at t[i]; false if it does not close on its line.
  auto skip_string = [&]() -> bool {
    const char q = t[i++];
    while (i < n && t[i] != q && t[i] != '\n') i += (q == '"' && t[i] == '\\') ? 2 : 1;
    if (i >= n || t[i] != q) return false;
    ++i;
    return true;
  };
  while (i < n) {
    if (line_start && depth == 0) {
      line_start = false;
      const std::size_t line = i;
      skip_blank();
      if (i < n && t[i] == '[') {
        Header h{line, i + 1 < n && t[i + 1] == '[', {}, false};
        i += h.array ? 2 : 1;
        int keys = 0;
        bool quoted = false;
        for (;;) {  // key (. key)*
          skip_blank();
          if (i >= n) return std::nullopt;
          if (t[i] == '"' || t[i] == '\'') {
            if (!skip_string()) return std::nullopt;
            quoted = quoted || keys == 0;
          } else {
            const std::size_t k = i;
            while (i < n && bare_key_char(t[i])) ++i;
            if (i == k) return std::nullopt;
            if (keys == 0) h.first = t.substr(k, i - k);
          }
          ++keys;
          skip_blank();
          if (i < n && t[i] == '.') {
            ++i;
            continue;
          }
          break;
        }
        if (quoted) h.first = {};
        if (i >= n || t[i] != ']') return std::nullopt;
        ++i;
        if (h.array) {
          if (i >= n || t[i] != ']') return std::nullopt;
          ++i;
        }
        h.simple = h.array && keys == 1 && !h.first.empty();
        skip_blank();
        if (i < n && t[i] == '#')
          while (i < n && t[i] != '\n') ++i;
        if (i < n && t[i] == '\r') ++i;
        if (i < n && t[i] != '\n') return std::nullopt;
        headers.push_back(h);
        continue;  // the newline is read below
      }
      continue;
    }
    const char c = t[i];
    if (c == '\n') {
      line_start = true;
      ++i;
    } else if (c == '#') {
      while (i < n && t[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      if (t.substr(i, 3) == std::string_view(c == '"' ? "\"\"\"" : "\'\'\'")) {
        const std::string_view close = t.substr(i, 3);
        i += 3;
        for (;;) {  // a multi-line string, closed by three quotes (and up to two more)
          if (i >= n) return std::nullopt;
          if (c == '"' && t[i] == '\\') {
            i += 2;
          } else if (t.substr(i, 3) == close) {
            i += 3;
            for (int extra = 0; extra < 2 && i < n && t[i] == c; ++extra) ++i;
            break;
          } else {
            ++i;
          }
        }
      } else if (!skip_string()) {
        return std::nullopt;
      }
    } else if (c == '[' || c == '{') {
      ++depth;
      ++i;
    } else if (c == ']' || c == '}') {
      if (--depth < 0) return std::nullopt;
      ++i;
    } else {
      ++i;
    }
  }
  if (depth != 0) return std::nullopt;
  return headers;
}

[[noreturn]] void throw_parse_error(const toml::parse_error& e, const std::filesystem::path& file) {
  const auto& src = e.source();
  throw InputError(
      {file.string(), static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)}, "",
      "malformed TOML: " + std::string(e.description()));
}

/// Puts the root tables of a later piece into the document; false where the whole
/// text must be parsed at once instead (a key that is not an array of tables there).
bool merge_piece(TomlDocument& doc, toml::table&& piece, int lines) {
  for (auto&& [key, node] : piece) {
    toml::array* add = node.as_array();
    if (!add) return false;
    for (const toml::node& e : *add)
      if (!e.is_table() || e.as_table()->is_inline()) return false;
    toml::node* have = doc.root.get(key.str());
    toml::array* into = have ? have->as_array() : nullptr;
    if (have && (!into || into->empty() || !into->back().is_table() ||
                 into->back().as_table()->is_inline()))
      return false;
    if (!have) {  // the array starts at its first header, in this piece
      into = doc.root.insert(key, std::move(*add)).first->second.as_array();
      doc.piece_lines[into] = lines;
      for (const toml::node& e : *into) doc.piece_lines[&e] = lines;
      continue;
    }
    for (toml::node& e : *add) {
      into->push_back(std::move(*e.as_table()));
      doc.piece_lines[&into->back()] = lines;
    }
  }
  return true;
}

constexpr std::size_t default_piece_bytes = std::size_t{1} << 20;

}  // namespace

std::vector<std::size_t> toml_piece_starts(std::string_view text, std::size_t min_piece_bytes) {
  const auto headers = top_level_headers(text);
  if (!headers) return {};
  // Each later piece begins with a `[[key]]` header and may hold only headers under a key
  // it has opened with `[[key]]` itself; where one names anything else, its piece joins
  // the one before.
  struct Piece {
    std::size_t start;
    std::vector<std::string_view> opened;
  };
  std::vector<Piece> pieces{{0, {}}};
  auto opened = [](const Piece& p, std::string_view key) {
    return std::find(p.opened.begin(), p.opened.end(), key) != p.opened.end();
  };
  for (const Header& h : *headers) {
    if (h.simple && h.offset - pieces.back().start >= min_piece_bytes) {
      pieces.push_back({h.offset, {h.first}});
      continue;
    }
    if (pieces.size() == 1) continue;  // the first piece may hold anything
    if (h.simple) {                    // a `[[key]]` opens its key in the current piece
      if (!opened(pieces.back(), h.first)) pieces.back().opened.push_back(h.first);
      continue;
    }
    while (pieces.size() > 1 && (h.first.empty() || !opened(pieces.back(), h.first))) {
      Piece last = std::move(pieces.back());
      pieces.pop_back();
      if (pieces.size() > 1)
        pieces.back().opened.insert(pieces.back().opened.end(), last.opened.begin(),
                                    last.opened.end());
    }
  }
  std::vector<std::size_t> starts;
  for (std::size_t k = 1; k < pieces.size(); ++k) starts.push_back(pieces[k].start);
  return starts;
}

TomlTable read_toml_text_in_pieces(std::string_view text, const std::filesystem::path& file,
                                   std::size_t min_piece_bytes) {
  auto doc = std::make_shared<TomlDocument>();
  doc->file = file;
  const std::string name = file.string();
  const std::vector<std::size_t> starts = text.size() >= 2 * min_piece_bytes
                                              ? toml_piece_starts(text, min_piece_bytes)
                                              : std::vector<std::size_t>{};
  bool whole = starts.empty();
  if (!whole) {
    // The pieces are parsed in parallel, then put together in order.
    struct Piece {
      std::size_t begin, end;
      int lines;  // before it
      std::optional<toml::table> root;
    };
    std::vector<Piece> pieces;
    std::size_t lines = 0, counted = 0;  // lines before `counted`
    for (std::size_t k = 0; k <= starts.size(); ++k) {
      const std::size_t begin = k == 0 ? 0 : starts[k - 1];
      lines += static_cast<std::size_t>(
          std::count(text.begin() + static_cast<std::ptrdiff_t>(counted),
                     text.begin() + static_cast<std::ptrdiff_t>(begin), '\n'));
      counted = begin;
      pieces.push_back({begin, k < starts.size() ? starts[k] : text.size(), static_cast<int>(lines),
                        std::nullopt});
    }
    std::atomic<bool> malformed{false};
    tbb::parallel_for(std::size_t{0}, pieces.size(), [&](std::size_t k) {
      if (malformed) return;
      try {
        pieces[k].root =
            toml::parse(text.substr(pieces[k].begin, pieces[k].end - pieces[k].begin), name);
      } catch (const toml::parse_error&) {
        malformed = true;  // parsed whole below, for toml++'s own message and position
      }
    });
    whole = malformed;
    doc->pieces = pieces.size();
    if (!whole) {
      doc->root = std::move(*pieces[0].root);
      for (std::size_t k = 1; k < pieces.size() && !whole; ++k)
        whole = !merge_piece(*doc, std::move(*pieces[k].root), pieces[k].lines);
    }
  }
  if (whole) {
    doc->root = toml::table{};
    doc->piece_lines.clear();
    doc->pieces = 1;
    try {
      doc->root = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
      throw_parse_error(e, file);
    }
  }
  const toml::table* root = &doc->root;
  return TomlTable(std::move(doc), root, "", 0);
}

TomlTable read_toml_text(std::string_view text, const std::filesystem::path& file) {
  return read_toml_text_in_pieces(text, file, default_piece_bytes);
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
