#pragma once
/// Colour pictures for reports (the cross-check's false-colour difference images):
/// 8-bit RGB PNGs, written atomically like the frames (a temporary name in the same
/// folder, then a rename). Failures are `OutputError`s naming the path.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace aeoss {

/// Writes `rgb` (interleaved R, G, B bytes, row-major, top row first; width·height·3
/// bytes) as a PNG. Throws `OutputError`, or std::invalid_argument for a size mismatch.
void write_png_rgb8(const std::filesystem::path& file, int width, int height,
                    const std::vector<std::uint8_t>& rgb);

}  // namespace aeoss
