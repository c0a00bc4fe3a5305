#include "app/compare_verb.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "output/output.hpp"

namespace aeoss {

void setup_compare(CLI::App& app, CompareOptions& o) {
  auto* cmd = app.add_subcommand(
      "compare", "how discernible two frames or sequences are (RMSE, PSNR, SSIM, ...)");
  cmd->add_option("a", o.a, "frame file or sequence folder")->required();
  cmd->add_option("b", o.b, "frame file or sequence folder")->required();
  cmd->add_option("--threshold", o.threshold,
                  "grey levels (of 255) a pixel must differ by to count (default 8)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", o.json, "print JSON");
}

namespace {

std::vector<std::string> frame_files(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (frame_number_of(e.path().filename().string()))
      names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json to_json(const ImageDifference& d) {
  return {{"rmse", d.rmse},
          {"psnr", std::isfinite(d.psnr) ? nlohmann::json(d.psnr) : nlohmann::json("inf")},
          {"ssim", d.ssim},
          {"max_difference", d.max_difference},
          {"share_over_threshold", d.share_over_threshold}};
}

std::string line(const ImageDifference& d) {
  return fmt::format("rmse {:7.3f}  psnr {:>7}  ssim {:.5f}  max {:5.1f}  over {:.5f}", d.rmse,
                     std::isfinite(d.psnr) ? fmt::format("{:.2f}", d.psnr) : "inf", d.ssim,
                     d.max_difference, d.share_over_threshold);
}

}  // namespace

CompareSummary run_compare(const CompareOptions& o) {
  for (const auto& p : {o.a, o.b})
    if (!std::filesystem::exists(p)) throw InputError({p.string()}, "", "no such file or folder");
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pairs;
  const bool sequences = std::filesystem::is_directory(o.a) && std::filesystem::is_directory(o.b);
  if (sequences) {
    const auto names = frame_files(o.a);
    if (names.empty())
      throw InputError({o.a.string()}, "", "no frame files (frame_NNNN.png|tif|exr)");
    for (const auto& n : names) {
      if (!std::filesystem::exists(o.b / n))
        throw InputError({(o.b / n).string()}, "", "frame missing from the second sequence");
      pairs.emplace_back(o.a / n, o.b / n);
    }
  } else if (std::filesystem::is_directory(o.a) || std::filesystem::is_directory(o.b)) {
    throw UsageError("compare: give two frame files or two sequence folders");
  } else {
    pairs.emplace_back(o.a, o.b);
  }
  CompareSummary s;
  s.overall = {0.0, std::numeric_limits<double>::infinity(), 1.0, 0.0, 0.0};
  for (const auto& [a, b] : pairs) {
    ImageDifference d;
    try {
      d = compare_images(read_grey(a), read_grey(b), o.threshold);
    } catch (const std::invalid_argument& e) {
      throw InputError({b.string()}, "", e.what());
    }
    s.frames.push_back({a.filename().string(), d});
    s.overall.rmse += d.rmse;
    s.overall.share_over_threshold += d.share_over_threshold;
    s.overall.psnr = std::min(s.overall.psnr, d.psnr);
    s.overall.ssim = std::min(s.overall.ssim, d.ssim);
    s.overall.max_difference = std::max(s.overall.max_difference, d.max_difference);
  }
  const auto n = static_cast<double>(s.frames.size());
  s.overall.rmse /= n;
  s.overall.share_over_threshold /= n;
  if (o.json) {
    nlohmann::json j = {{"a", o.a.string()},
                        {"b", o.b.string()},
                        {"threshold", o.threshold},
                        {"summary", to_json(s.overall)}};
    if (sequences) {
      j["frames"] = nlohmann::json::array();
      for (const auto& f : s.frames)
        j["frames"].push_back({{"file", f.name}, {"difference", to_json(f.difference)}});
    }
    fmt::print("{}\n", j.dump(2));
  } else {
    if (sequences)
      for (const auto& f : s.frames) fmt::print("{}  {}\n", f.name, line(f.difference));
    fmt::print("{}{}  (threshold {} levels)\n",
               sequences ? fmt::format("{} frames: ", s.frames.size()) : "", line(s.overall),
               o.threshold);
  }
  return s;
}

}  // namespace aeoss
