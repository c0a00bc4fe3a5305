#pragma once
/// The ground-truth image of a frame (`truth/frame_0001.exr`, see analysis/truth.hpp):
/// one scan-line OpenEXR file with channels `object` (uint32, the truth object id; 0
/// where nothing is seen), `class` (uint32, the class id; 0 where nothing is seen) and
/// `Z` (float, the range in metres from the sensor; infinity where nothing is seen).
/// Built in memory (without compression and with `runs`, directly from the ids' runs,
/// core/id_runs.hpp: see below; with the others, by OpenEXR from the images), then
/// written atomically like every output; no time stamp or other varying attribute, so
/// equal images give equal bytes.
///
/// Compression: lossless only. The default, `runs`, was chosen by measurement
/// (truth_bench's BM_truth_exr, the table in docs/ground-truth.md): OpenEXR's zip, its
/// zlib streams written from the ids' runs (output/zlib_stream.hpp) with the range's
/// bytes stored, 1.3 MB and 0.5 ms of CPU a 640×480 frame, against 3.7 MB and 0.7 ms
/// for none and 16–26 ms for zip, zips and piz.
#include <cstdint>
#include <filesystem>
#include <span>

#include "core/id_runs.hpp"
#include "core/image.hpp"
#include "core/named.hpp"

namespace aeoss {

struct TruthImage {
  Image<std::uint32_t> object;
  Image<std::uint32_t> category;
  DepthImage range;
};

/// OpenEXR's lossless compressions (zip and zips at zlib level 1), and `runs`: OpenEXR's
/// zip, encoded from the ids' runs with no search for matches (the range stored).
enum class TruthCompression { none, rle, zips, zip, piz, runs };
constexpr TruthCompression default_truth_compression = TruthCompression::runs;
inline constexpr Named<TruthCompression> truth_compression_names[] = {
    {TruthCompression::runs, "runs"}, {TruthCompression::none, "none"},
    {TruthCompression::rle, "rle"},   {TruthCompression::zips, "zips"},
    {TruthCompression::zip, "zip"},   {TruthCompression::piz, "piz"}};
constexpr std::span<const Named<TruthCompression>> names(TruthCompression) {
  return truth_compression_names;
}

/// Writes the ids' runs and the range (equal sizes) as one truth EXR.
void write_truth_image(const std::filesystem::path& file, const IdRuns& ids,
                       const DepthImage& range,
                       TruthCompression compression = default_truth_compression);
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
