#pragma once
/// An image file encoded through the image codec (OpenImageIO, output/image_codec.hpp)
/// into memory, its format chosen by the file name's extension, so that the file itself
/// is written by `write_bytes_atomically`, every write checked. A failure is an
/// `OutputError` naming `file`.
#include <filesystem>
#include <vector>

#include "output/image_codec.hpp"

namespace aeoss {

std::vector<unsigned char> encode_image(const std::filesystem::path& file,
                                        const codec::Layout& layout, const void* pixels);

}  // namespace aeoss
