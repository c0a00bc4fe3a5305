#include "output/rgb_image.hpp"

#include <OpenImageIO/imageio.h>

#include <stdexcept>

#include "output/atomic_file.hpp"
#include "output/oiio_encode.hpp"

namespace aeoss {

void write_png_rgb8(const std::filesystem::path& file, int width, int height,
                    const std::vector<std::uint8_t>& rgb) {
  if (width < 1 || height < 1 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::invalid_argument("write_png_rgb8: the pixel data does not match the size");
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  const std::vector<unsigned char> bytes =
      encode_with_oiio(file, spec, OIIO::TypeDesc::UINT8, rgb.data());
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

}  // namespace aeoss
