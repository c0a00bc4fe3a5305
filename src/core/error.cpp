#include "core/error.hpp"

namespace aeoss {

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {
/// Control characters (from the input: a file name, a key, a name or a parser's quote of
/// the text) written as escapes, so that the message stays one line.
std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

std::string format_input_error(const SourceLocation& where, const std::string& key,
                               const std::string& what) {
  std::string text = where.str();
  if (!key.empty()) text += ": " + key;
  return one_line(text + ": " + what);
}
}  // namespace

InputError::InputError(SourceLocation where, std::string key, std::string what)
    : std::runtime_error(format_input_error(where, key, what)),
      where_(std::move(where)),
      key_(std::move(key)) {}

}  // namespace aeoss
