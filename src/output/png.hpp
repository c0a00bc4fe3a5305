#pragma once
/// PNG encoding in memory with libspng: grey, 8 or 16 bits, the description as a `tEXt`
/// chunk with the keyword `Description` (OpenImageIO reads it as `ImageDescription`).
/// The bytes are a function of the pixels, the description and the settings alone.
///
/// The default settings were chosen by measurement (`build/bench/batch_bench
/// --benchmark_filter=png_level`, docs/output.md) on the fly-in's first frame, 640×480,
/// through the noisy FLIR preset and the noiseless visual one: zlib level 1, no row
/// filters, run-length strategy (Z_RLE) — the cheapest of those measured that keeps both
/// small (FLIR 3.0 ms of CPU for 266 701 bytes, visual 0.4 ms for 7 874 bytes).
#include <cstdint>
#include <string>
#include <vector>

namespace aeoss {

struct PngSettings {
  int level = 1;             ///< zlib level, 0 (store) to 9
  bool all_filters = false;  ///< per-row choice among the five filters; false: none
  int strategy = 3;          ///< zlib strategy (1 filtered, 2 Huffman only, 3 RLE); -1: libspng's
};

/// `pixels`: width × height samples, rows top to bottom; 16-bit samples in host order.
/// Throws `std::runtime_error` naming libspng's reason when encoding fails.
std::vector<unsigned char> encode_png(const std::uint8_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});
std::vector<unsigned char> encode_png(const std::uint16_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});

}  // namespace aeoss
