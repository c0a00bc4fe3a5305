#pragma once
/// The ground-truth image of a frame (`truth/frame_0001.exr`, see analysis/truth.hpp):
/// one OpenEXR file, losslessly compressed (ZIP), with channels `object` (uint32, the
/// truth object id; 0 where nothing is seen), `class` (uint32, the class id; 0 where
/// nothing is seen) and `Z` (float, the range in metres from the sensor; infinity
/// where nothing is seen). Written atomically, like every output.
#include <cstdint>
#include <filesystem>

#include "core/image.hpp"

namespace aeoss {

struct TruthImage {
  Image<std::uint32_t> object;
  Image<std::uint32_t> category;
  DepthImage range;
};

void write_truth_image(const std::filesystem::path& file, const TruthImage& image);
/// Reads one back; throws `InputError` naming the file.
TruthImage read_truth_image(const std::filesystem::path& file);

}  // namespace aeoss
