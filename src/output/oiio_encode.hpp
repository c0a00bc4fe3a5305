#pragma once
/// An image file encoded by OpenImageIO into memory (its format chosen by the file
/// name's extension), so that the file itself is written by `write_bytes_atomically`,
/// every write checked. A failure is an `OutputError` naming `file`.
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <vector>

namespace aeoss {

std::vector<unsigned char> encode_with_oiio(const std::filesystem::path& file,
                                            const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                                            const void* data);

}  // namespace aeoss
