#pragma once
/// Two id images of one frame (the truth's object and class ids) as runs along each
/// line: what the truth's figures find in one pass over the face ids, and all that its
/// EXR writer and run-length masks need, so that the images are filled only for those
/// who ask for them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.hpp"

namespace aeoss {

struct IdRuns {
  struct Run {
    int first = 0;  ///< its first element; it ends where the line's next run starts
    std::uint32_t object = 0, category = 0;
  };
  int width = 0, height = 0;
  /// Line y's runs are runs[line[y]] … runs[line[y + 1] − 1], in order, the first at 0.
  std::vector<Run> runs;
  std::vector<std::size_t> line;

  /// Where run r of line y ends (one past its last element).
  [[nodiscard]] int end(int y, std::size_t r) const {
    return r + 1 < line[static_cast<std::size_t>(y) + 1] ? runs[r + 1].first : width;
  }
  /// The image of one of the ids (`&Run::object` or `&Run::category`).
  [[nodiscard]] Image<std::uint32_t> image(std::uint32_t Run::*id) const {
    Image<std::uint32_t> out(width, height, unset);
    for (int y = 0; y < height; ++y) {
      std::uint32_t* row = out.row(y);
      for (std::size_t r = line[static_cast<std::size_t>(y)];
           r < line[static_cast<std::size_t>(y) + 1]; ++r)
        std::fill(row + runs[r].first, row + end(y, r), runs[r].*id);
    }
    return out;
  }
  [[nodiscard]] Image<std::uint32_t> object_image() const { return image(&Run::object); }
  [[nodiscard]] Image<std::uint32_t> category_image() const { return image(&Run::category); }
};

/// The runs of two id images of equal size: maximal runs of equal (object, category).
inline IdRuns id_runs(const Image<std::uint32_t>& object, const Image<std::uint32_t>& category) {
  IdRuns out;
  out.width = object.width;
  out.height = object.height;
  out.line.reserve(static_cast<std::size_t>(object.height) + 1);
  out.line.push_back(0);
  for (int y = 0; y < object.height; ++y) {
    const std::uint32_t *o = object.row(y), *c = category.row(y);
    for (int x = 0; x < object.width;) {
      const int first = x;
      const std::uint32_t a = o[x], b = c[x];
      while (++x < object.width && o[x] == a && c[x] == b) {
      }
      out.runs.push_back({first, a, b});
    }
    out.line.push_back(out.runs.size());
  }
  return out;
}

}  // namespace aeoss
