#pragma once
/// Writing a file atomically: `write` fills a temporary file beside the final name
/// (same folder, so the rename cannot cross file systems; same extension, since
/// OpenImageIO picks the format from it) and returns an empty string or what went
/// wrong; then the temporary file is renamed onto the final name. On any failure the
/// temporary file is removed and an `OutputError` names the final path and the reason.
#include <filesystem>
#include <functional>
#include <string>

namespace aeoss {

void write_atomically(
    const std::filesystem::path& file,
    const std::function<std::string(const std::filesystem::path& temporary)>& write);

}  // namespace aeoss
