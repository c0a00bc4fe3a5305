#include "output/rgb_image.hpp"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <system_error>

#include "core/error.hpp"

namespace aeoss {

void write_png_rgb8(const std::filesystem::path& file, int width, int height,
                    const std::vector<std::uint8_t>& rgb) {
  if (width < 1 || height < 1 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::invalid_argument("write_png_rgb8: the pixel data does not match the size");
  // A temporary name beside the file that keeps its extension (OpenImageIO picks the
  // format from it) and is unique to this process and call.
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path tmp =
      file.parent_path() / fmt::format(".{}.{}-{}.tmp{}", file.stem().string(), getpid(), counter++,
                                       file.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  bool ok =
      out && out->open(tmp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
  if (out) ok = out->close() && ok;
  std::error_code ec;
  if (!ok) {
    const std::string why = out ? out->geterror() : OIIO::geterror();
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: cannot write: {}", file.string(), why));
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw OutputError(fmt::format("{}: cannot write: {}", file.string(), ec.message()));
  }
}

}  // namespace aeoss
