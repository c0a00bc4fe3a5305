#pragma once
/// `aeoss compare A B`: how discernible two frames, or two sequences, are (see
/// analysis/image_difference.hpp for the measures). A and B are image files, or sequence folders
/// whose frame files (`frame_*.png|tif|exr`) are matched by name; for sequences each
/// frame's line is printed and then the summary: mean RMSE, lowest PSNR, lowest SSIM,
/// largest difference, mean share over the threshold. `--json` prints the same as JSON.
/// `--threshold` is in grey levels of 255 (default 8, about 3 % of full scale).
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/image_difference.hpp"

namespace CLI {
class App;
}

namespace aeoss {

struct CompareOptions {
  std::filesystem::path a, b;
  double threshold = 8.0;
  bool json = false;
};

struct FrameComparison {
  std::string name;
  ImageDifference difference;
};

struct CompareSummary {
  std::vector<FrameComparison> frames;
  ImageDifference overall;  ///< mean RMSE and share, lowest PSNR and SSIM, largest difference
};

void setup_compare(CLI::App& app, CompareOptions& options);
/// Compares and prints; throws `InputError` for missing or mismatched inputs.
CompareSummary run_compare(const CompareOptions& options);

}  // namespace aeoss
