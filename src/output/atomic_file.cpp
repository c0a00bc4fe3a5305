#include "output/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <system_error>

#include "core/error.hpp"

namespace aeoss {

namespace {
/// Unique to this process and call, hidden (a leading dot) so that a folder listing or
/// `ffmpeg -i frame_%04d.png` never picks it up.
std::filesystem::path temporary_beside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.parent_path() / fmt::format(".{}.{}-{}.tmp{}", file.stem().string(), getpid(),
                                          counter++, file.extension().string());
}
}  // namespace

void write_atomically(const std::filesystem::path& file,
                      const std::function<std::string(const std::filesystem::path&)>& write) {
  const std::filesystem::path tmp = temporary_beside(file);
  std::string why;
  try {
    why = write(tmp);
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::error_code ec;
  if (why.empty()) {
    std::filesystem::rename(tmp, file, ec);
    if (!ec) return;
    why = ec.message();
  }
  std::filesystem::remove(tmp, ec);
  throw OutputError(fmt::format("{}: cannot write: {}", file.string(), why));
}

}  // namespace aeoss
