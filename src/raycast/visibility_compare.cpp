#include "raycast/visibility_compare.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace aeoss {

namespace {

/// True if the 3×3 neighbourhood of (x, y) holds a face id other than its own.
bool near_edge(const FaceIdImage& img, int x, int y) {
  const unsigned own = img.at(x, y);
  for (int j = std::max(0, y - 1); j <= std::min(img.height - 1, y + 1); ++j)
    for (int i = std::max(0, x - 1); i <= std::min(img.width - 1, x + 1); ++i)
      if (img.at(i, j) != own) return true;
  return false;
}

/// True if `face` occurs in the 3×3 neighbourhood of (x, y).
bool seen_near(const FaceIdImage& img, int x, int y, unsigned face) {
  for (int j = std::max(0, y - 1); j <= std::min(img.height - 1, y + 1); ++j)
    for (int i = std::max(0, x - 1); i <= std::min(img.width - 1, x + 1); ++i)
      if (img.at(i, j) == face) return true;
  return false;
}

std::uint32_t object_of(const Environment& env, unsigned face) {
  return face == no_face ? sky_object : env.faces[face].object;
}

void sort_pairs(std::vector<ObjectPair>& pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const ObjectPair& a, const ObjectPair& b) {
    return std::make_tuple(b.interior(), b.coplanar, b.edge, a.scan_object, a.ray_object) <
           std::make_tuple(a.interior(), a.coplanar, a.edge, b.scan_object, b.ray_object);
  });
}

void add_counts(ObjectPair& to, const ObjectPair& from) {
  to.edge += from.edge;
  to.scan_line_wrong += from.scan_line_wrong;
  to.ray_casting_wrong += from.ray_casting_wrong;
  to.coplanar += from.coplanar;
}

}  // namespace

Comparison compare_visibility(const Environment& env, const FaceIdImage& scan_face,
                              const DepthImage& scan_depth, const Visibility& ray,
                              const VisibilityCompareOptions& options) {
  const int w = scan_face.width, h = scan_face.height;
  if (ray.face.width != w || ray.face.height != h || scan_depth.width != w ||
      scan_depth.height != h || ray.depth.width != w || ray.depth.height != h)
    throw std::invalid_argument("compare_visibility: the images differ in size");
  Comparison out;
  out.pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.classes = Image<PixelClass>(w, h, PixelClass::agree);
  std::map<std::pair<std::uint32_t, std::uint32_t>, ObjectPair> pairs;
  const double parallel_cosine = std::cos(glm::radians(options.coplanar_degrees));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const unsigned fs = scan_face.at(x, y), fr = ray.face.at(x, y);
      if (fs == fr) {
        ++out.agreeing;
        continue;
      }
      const std::uint32_t os = object_of(env, fs), orr = object_of(env, fr);
      ObjectPair& pair = pairs[{os, orr}];
      pair.scan_object = os;
      pair.ray_object = orr;
      PixelClass c;
      const double ds = scan_depth.at(x, y), dr = ray.depth.at(x, y);
      const double nearer = std::min(ds, dr);
      const double tolerance = options.depth_absolute + options.depth_relative * nearer;
      // Coplanar layers make the ray's image speckled (each ray picks its own of two
      // faces at one depth), so for them only the scan-line image's edges count. Equal
      // depths on faces that are not parallel are their line of intersection instead.
      const bool coplanar = std::abs(ds - dr) <= tolerance && fs != no_face && fr != no_face &&
                            glm::dot(env.faces[fs].normal, env.faces[fr].normal) >= parallel_cosine;
      if (near_edge(scan_face, x, y) || (!coplanar && near_edge(ray.face, x, y))) {
        c = PixelClass::edge;
        ++pair.edge;
        if (dr > ds + tolerance && !seen_near(scan_face, x, y, fr)) ++out.ray_casting_holes;
        if (ds > dr + tolerance && !seen_near(ray.face, x, y, fs)) ++out.scan_line_holes;
      } else {
        if (dr < ds - tolerance) {
          c = PixelClass::scan_line_wrong;
        } else if (ds < dr - tolerance) {
          c = PixelClass::ray_casting_wrong;
        } else {
          // Coplanar within tolerance (both finite here): the stated priority decides.
          const Layer ls = env.objects[os].layer, lr = env.objects[orr].layer;
          c = ls > lr ? PixelClass::scan_line_wrong : PixelClass::coplanar;
        }
        if (c == PixelClass::scan_line_wrong) ++pair.scan_line_wrong;
        if (c == PixelClass::ray_casting_wrong) ++pair.ray_casting_wrong;
        if (c == PixelClass::coplanar) ++pair.coplanar;
      }
      out.classes.at(x, y) = c;
    }
  }
  for (const auto& [key, pair] : pairs) {
    out.edge_disagreement += pair.edge;
    out.scan_line_wrong += pair.scan_line_wrong;
    out.ray_casting_wrong += pair.ray_casting_wrong;
    out.coplanar += pair.coplanar;
    out.pairs.push_back(pair);
  }
  out.interior_disagreement = out.scan_line_wrong + out.ray_casting_wrong;
  out.agreement =
      out.pixels ? static_cast<double>(out.agreeing) / static_cast<double>(out.pixels) : 1.0;
  sort_pairs(out.pairs);
  return out;
}

Comparison compare_antialiased(const Environment& env, const FaceIdImage& scan_face,
                               const DepthImage& scan_depth, const Supersampled& ray,
                               const VisibilityCompareOptions& options) {
  return compare_visibility(env, scan_face, scan_depth, Visibility{ray.majority, ray.depth},
                            options);
}

double ToneDifference::rmse() const {
  return pixels ? std::sqrt(sum_squares / static_cast<double>(pixels)) : 0.0;
}

double ToneDifference::outlier_fraction() const {
  return pixels ? static_cast<double>(outliers) / static_cast<double>(pixels) : 0.0;
}

ToneDifference compare_tones(const ToneImage& a, const ToneImage& b, double outlier_levels) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("compare_tones: the images differ in size");
  ToneDifference out;
  out.pixels = a.pixels.size();
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = std::abs(static_cast<double>(a.pixels[i]) - b.pixels[i]);
    out.sum_squares += d * d;
    out.max_abs = std::max(out.max_abs, d);
    out.outliers += d > outlier_levels;
  }
  return out;
}

void accumulate(ToneDifference& a, const ToneDifference& b) {
  a.pixels += b.pixels;
  a.sum_squares += b.sum_squares;
  a.max_abs = std::max(a.max_abs, b.max_abs);
  a.outliers += b.outliers;
}

std::string object_name(const Environment& env, std::uint32_t object) {
  return object == sky_object || object >= env.objects.size() ? "sky" : env.objects[object].name;
}

void accumulate(Comparison& a, const Comparison& b) {
  a.pixels += b.pixels;
  a.agreeing += b.agreeing;
  a.agreement = a.pixels ? static_cast<double>(a.agreeing) / static_cast<double>(a.pixels) : 1.0;
  a.edge_disagreement += b.edge_disagreement;
  a.interior_disagreement += b.interior_disagreement;
  a.scan_line_wrong += b.scan_line_wrong;
  a.ray_casting_wrong += b.ray_casting_wrong;
  a.coplanar += b.coplanar;
  a.scan_line_holes += b.scan_line_holes;
  a.ray_casting_holes += b.ray_casting_holes;
  for (const ObjectPair& p : b.pairs) {
    auto it = std::find_if(a.pairs.begin(), a.pairs.end(), [&](const ObjectPair& q) {
      return q.scan_object == p.scan_object && q.ray_object == p.ray_object;
    });
    if (it == a.pairs.end())
      a.pairs.push_back(p);
    else
      add_counts(*it, p);
  }
  sort_pairs(a.pairs);
}

std::vector<std::uint8_t> false_colour(const Comparison& comparison, const FaceIdImage& scan_face) {
  const Image<PixelClass>& classes = comparison.classes;
  std::vector<std::uint8_t> rgb(classes.size() * 3);
  for (std::size_t i = 0; i < classes.size(); ++i) {
    std::array<std::uint8_t, 3> c{};
    switch (classes.pixels[i]) {
      case PixelClass::agree: {
        const unsigned f = i < scan_face.size() ? scan_face.pixels[i] : no_face;
        const auto grey = static_cast<std::uint8_t>(f == no_face ? 24 : 80 + (f * 37u) % 96u);
        c = {grey, grey, grey};
        break;
      }
      case PixelClass::edge:
        c = {255, 220, 0};
        break;
      case PixelClass::scan_line_wrong:
        c = {255, 0, 0};
        break;
      case PixelClass::ray_casting_wrong:
        c = {40, 90, 255};
        break;
      case PixelClass::coplanar:
        c = {0, 220, 0};
        break;
    }
    std::copy(c.begin(), c.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * i));
  }
  return rgb;
}

}  // namespace aeoss
