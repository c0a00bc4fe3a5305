#include "output/rgb_image.hpp"

#include <stdexcept>

#include "output/atomic_file.hpp"
#include "output/image_encode.hpp"

namespace aeoss {

void write_png_rgb8(const std::filesystem::path& file, int width, int height,
                    const std::vector<std::uint8_t>& rgb) {
  if (width < 1 || height < 1 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::invalid_argument("write_png_rgb8: the pixel data does not match the size");
  using codec::Sample;
  const codec::Layout layout{
      width, height, {"R", "G", "B"}, {Sample::uint8, Sample::uint8, Sample::uint8}, -1, {}};
  const std::vector<unsigned char> bytes = encode_image(file, layout, rgb.data());
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

}  // namespace aeoss
