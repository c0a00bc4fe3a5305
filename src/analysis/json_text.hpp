#pragma once
/// JSON text written directly, as nlohmann::json's dump() writes the same values: for
/// files whose tree would cost more to build than to write (the truth records, the
/// sequence's COCO file).
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

namespace aeoss {

/// JSON text as nlohmann::json's dump() writes it: numbers by its own conversion (the
/// shortest that reads back, Grisu2; a whole double with ".0"; null for a non-finite
/// one), strings with its escapes. The callers write keys in the order its std::map
/// keeps them, sorted.
class JsonText {
 public:
  explicit JsonText(std::string& out) : out_(out) {}
  JsonText& raw(std::string_view s) {
    out_ += s;
    return *this;
  }
  JsonText& key(std::string_view k) {
    string(k);
    out_ += ':';
    return *this;
  }
  JsonText& number(double x) {
    if (!std::isfinite(x)) return raw("null");
    char buffer[64];
    const char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, x);
    out_.append(buffer, static_cast<std::size_t>(end - buffer));
    return *this;
  }
  JsonText& integer(std::int64_t x) {
    const fmt::format_int digits(x);
    out_.append(digits.data(), digits.size());
    return *this;
  }
  /// The values separated by commas (no brackets), through a buffer on the stack: a
  /// mask's run lengths are thousands of them.
  JsonText& integers(std::span<const std::uint32_t> values) {
    char buffer[4096];
    std::size_t used = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (used > sizeof buffer - 16) {  // room for a comma and ten digits
        out_.append(buffer, used);
        used = 0;
      }
      if (i > 0) buffer[used++] = ',';
      const fmt::format_int digits(values[i]);
      std::memcpy(buffer + used, digits.data(), digits.size());
      used += digits.size();
    }
    out_.append(buffer, used);
    return *this;
  }
  JsonText& boolean(bool b) { return raw(b ? "true" : "false"); }
  JsonText& string(std::string_view s) {
    out_ += '"';
    for (const char c : s) {
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\b':
          out_ += "\\b";
          break;
        case '\t':
          out_ += "\\t";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\f':
          out_ += "\\f";
          break;
        case '\r':
          out_ += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) <= 0x1f)
            out_ += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
          else
            out_ += c;
      }
    }
    out_ += '"';
    return *this;
  }

 private:
  std::string& out_;
};

}  // namespace aeoss
