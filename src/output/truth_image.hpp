#pragma once
/// The ground-truth image of a frame (`truth/frame_0001.exr`, see analysis/truth.hpp):
/// one scan-line OpenEXR file with channels `object` (uint32, the truth object id; 0
/// where nothing is seen), `class` (uint32, the class id; 0 where nothing is seen) and
/// `Z` (float, the range in metres from the sensor; infinity where nothing is seen).
/// Written with OpenEXR into memory, then atomically like every output; no time stamp
/// or other varying attribute, so equal images give equal bytes.
///
/// Compression: lossless only. The default, `none`, was chosen by measurement (the
/// table in docs/ground-truth.md): every compression OpenEXR offers costs more CPU per
/// frame than rendering the frame (zip 18 ms, piz 19 ms, rle 6 ms against none 0.6 ms
/// for a 640×480 frame), while the cost of `--truth` must stay a small part of the render.
#include <cstdint>
#include <filesystem>

#include "core/image.hpp"

namespace aeoss {

struct TruthImage {
  Image<std::uint32_t> object;
  Image<std::uint32_t> category;
  DepthImage range;
};

/// OpenEXR's lossless compressions (zip and zips at zlib level 1).
enum class TruthCompression { none, rle, zips, zip, piz };
constexpr TruthCompression default_truth_compression = TruthCompression::none;

/// Writes the three images (equal sizes) as one truth EXR.
void write_truth_image(const std::filesystem::path& file, const Image<std::uint32_t>& object,
                       const Image<std::uint32_t>& category, const DepthImage& range,
                       TruthCompression compression = default_truth_compression);
inline void write_truth_image(const std::filesystem::path& file, const TruthImage& image,
                              TruthCompression compression = default_truth_compression) {
  write_truth_image(file, image.object, image.category, image.range, compression);
}
/// Reads one back (any compression); throws `InputError` naming the file.
TruthImage read_truth_image(const std::filesystem::path& file);

}  // namespace aeoss
