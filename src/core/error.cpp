#include "core/error.hpp"

namespace aeoss {

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {
std::string format_input_error(const SourceLocation& where, const std::string& key,
                               const std::string& what) {
  std::string text = where.str();
  if (!key.empty()) text += ": " + key;
  return text + ": " + what;
}
}  // namespace

InputError::InputError(SourceLocation where, std::string key, std::string what)
    : std::runtime_error(format_input_error(where, key, what)),
      where_(std::move(where)),
      key_(std::move(key)) {}

}  // namespace aeoss
