#pragma once
/// Reading TOML descriptions with every value's source location kept.
///
/// `TomlTable` wraps one table of a parsed document. Each accessor marks its key as
/// read; `finish()` turns any key left unread into an error ("unknown key"), so a typo
/// is never silently ignored. Every error is an `InputError` naming
/// `file:line:column`, the key's dotted path (`waypoint[2].lat`) and what is wrong.
/// Used by `src/scene/` and `src/flight/` only: renderers never see TOML.
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/environment.hpp"
#include "core/error.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace aeoss {

/// An inclusive range a number must lie in.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool exclusive_min = false;  ///< `min` itself is not allowed (for "positive")
};
inline constexpr Range positive{0.0, std::numeric_limits<double>::infinity(), true};
inline constexpr Range non_negative{0.0, std::numeric_limits<double>::infinity(), false};

class TomlDocument;
class TomlTable;

/// A string read from a file, with where it stands.
struct LocatedString {
  std::string value;
  SourceLocation where;
};
TomlTable read_toml_text(std::string_view text, const std::filesystem::path& file);

class TomlTable {
 public:
  /// A required number (integers are accepted as numbers).
  double number(std::string_view key, Range range = {}) const;
  double number_or(std::string_view key, double fallback, Range range = {}) const;
  /// A required integer.
  long long integer(std::string_view key, Range range = {}) const;
  long long integer_or(std::string_view key, long long fallback, Range range = {}) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;
  std::vector<double> number_array(std::string_view key, Range range = {}) const;
  /// A required array of strings, each with its own location.
  std::vector<LocatedString> string_array(std::string_view key) const;
  bool has(std::string_view key) const;

  TomlTable table(std::string_view key) const;
  std::optional<TomlTable> optional_table(std::string_view key) const;
  /// An array of tables (`[[key]]`); empty when absent.
  std::vector<TomlTable> tables(std::string_view key) const;

  /// Where the key's value starts (or where this table starts, for an empty key).
  SourceLocation location(std::string_view key = {}) const;
  /// The key's dotted path from the document root.
  std::string path(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;

  /// Fails on the first key of this table that no accessor read.
  void finish() const;

  /// The file this table was read from.
  const std::filesystem::path& file() const;
  /// How many pieces toml++ parsed the document in (1 unless it was large; see
  /// `toml_piece_starts`).
  std::size_t pieces() const;
  /// The whole document, one line per key and value with its line and column, in key
  /// order (for tests: a document read in pieces lists as the same text read whole).
  std::string document_listing() const;

 private:
  friend TomlTable read_toml_text_in_pieces(std::string_view text,
                                            const std::filesystem::path& file,
                                            std::size_t min_piece_bytes);
  TomlTable(std::shared_ptr<const TomlDocument> doc, const toml::table* table, std::string prefix,
            int line_offset);
  const toml::node* get(std::string_view key) const;
  const toml::node& require(std::string_view key) const;
  double checked(std::string_view key, double value, Range range) const;
  /// Lines to add to toml++'s line of node n (this table's or a later piece's).
  int lines_before(const toml::node* n) const;
  SourceLocation where(const toml::node& n) const;

  std::shared_ptr<const TomlDocument> doc_;
  const toml::table* table_;
  std::string prefix_;
  int line_offset_;  ///< lines before the piece of the document this table was parsed from
};

/// Where `read_toml_text` cuts a large text into pieces that toml++ parses one by one:
/// the byte offsets of the pieces after the first, each a top-level `[[key]]` header
/// line at least `min_piece_bytes` after the last cut, whose piece names no other root
/// table. Empty when the text is not cut. (toml++ 3.3 checks each dotted key's parent
/// against every dotted table made so far in the document, which is quadratic in the
/// number of objects.)
std::vector<std::size_t> toml_piece_starts(std::string_view text, std::size_t min_piece_bytes);
/// Parses text as `read_toml_text` does, cutting it where `toml_piece_starts` says.
TomlTable read_toml_text_in_pieces(std::string_view text, const std::filesystem::path& file,
                                   std::size_t min_piece_bytes);

/// A whole file's bytes; a missing or unreadable file is an `InputError` ("cannot open file").
std::string read_file_text(const std::filesystem::path& file);
/// Parses a whole file; a missing file or malformed TOML is an `InputError`.
TomlTable read_toml_file(const std::filesystem::path& file);

/// A table's `lat` (−90 to 90°), `lon` (−180 to 180°) and `height` (−12 000 m to
/// `highest` metres).
Geodetic read_geodetic(const TomlTable& table, double highest);
/// Parses text as if it were the named file (for tests and in-memory descriptions).
TomlTable read_toml_text(std::string_view text, const std::filesystem::path& file);

}  // namespace aeoss
