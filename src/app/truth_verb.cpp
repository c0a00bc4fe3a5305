#include "app/truth_verb.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "analysis/json_text.hpp"
#include "app/batch.hpp"
#include "app/frame_terrain.hpp"
#include "app/pipeline.hpp"
#include "core/stopwatch.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "output/truth_image.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

namespace aeoss {

namespace {
std::string truth_stem(int frame, int frame_count) {
  const std::string name = frame_file_name(frame, frame_count, ImageFormat::exr);
  return name.substr(0, name.size() - 4);
}
}  // namespace

TruthWriter::TruthWriter(const Environment& env, const std::filesystem::path& directory,
                         int frame_count, double min_visible_pixels, TruthCompression compression)
    : env_(env),
      legend_(make_legend(env)),
      folder_(directory / "truth"),
      frame_count_(frame_count),
      min_pixels_(min_visible_pixels),
      compression_(compression) {
  create_output_folder(folder_);
}

bool TruthWriter::has_frame(int frame) const {
  const std::string stem = truth_stem(frame, frame_count_);
  return std::filesystem::exists(folder_ / (stem + ".exr")) &&
         std::filesystem::exists(folder_ / (stem + ".json"));
}

namespace {

/// What the sequence files hold of one object in one frame.
struct ShareObject {
  std::int64_t id = 0, class_id = 0;
  std::string name, category;
  std::int64_t bbox[4] = {0, 0, 0, 0};  ///< all 0 when the mask is empty
  std::uint64_t mask_pixels = 0;
  double visible_pixels = 0.0, unoccluded_pixels = 0.0, visible_fraction = 0.0, range = 0.0;
  double nearest_range = 0.0;  ///< not finite: none (no mask, or null in the record)
  double azimuth = 0.0, elevation = 0.0;
  bool truncated = false, below_threshold = false;
  std::string segmentation;  ///< its JSON text
};

/// What the sequence files hold of one frame: the fields of its record they use.
struct ShareFrame {
  int frame = 0;
  double time = 0.0;
  std::int64_t width = 0, height = 0;
  std::string file, truth_image;
  std::vector<ShareObject> objects;
};

/// A CSV field (RFC 4180): as it is, or quoted, with quotes doubled, when it holds a
/// comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The frame's COCO image entry, its COCO annotations and its objects.csv rows, as the
/// dump() of their trees would write them (keys in order). `objects`: the legend's
/// object count, which numbers the annotations (frame − 1) · objects + id.
void write_share(const ShareFrame& f, std::int64_t objects, std::string& image,
                 std::string& annotations, std::string& csv) {
  JsonText i(image);
  i.raw("{").key("file_name").string(f.file).raw(",").key("frame").integer(f.frame).raw(",");
  i.key("height").integer(f.height).raw(",").key("id").integer(f.frame).raw(",");
  i.key("time").number(f.time).raw(",").key("truth_image").string(f.truth_image).raw(",");
  i.key("width").integer(f.width).raw("}");
  JsonText a(annotations), c(csv);
  for (const ShareObject& o : f.objects) {
    a.raw(annotations.empty() ? "{" : ",{").key("area");
    a.integer(static_cast<std::int64_t>(o.mask_pixels)).raw(",").key("bbox").raw("[");
    for (int k = 0; k < 4; ++k) a.raw(k ? "," : "").integer(o.bbox[k]);
    a.raw("],").key("below_threshold").boolean(o.below_threshold).raw(",");
    a.key("category_id").integer(o.class_id).raw(",").key("id");
    a.integer((f.frame - 1) * objects + o.id).raw(",");
    if (o.below_threshold) a.key("ignore").integer(1).raw(",");
    a.key("image_id").integer(f.frame).raw(",").key("iscrowd").integer(0).raw(",");
    a.key("object").string(o.name).raw(",").key("object_id").integer(o.id).raw(",");
    a.key("range").number(o.range).raw(",").key("segmentation").raw(o.segmentation).raw(",");
    a.key("truncated").boolean(o.truncated).raw(",").key("unoccluded_pixels");
    a.number(o.unoccluded_pixels).raw(",").key("visible_fraction").number(o.visible_fraction);
    a.raw(",").key("visible_pixels").number(o.visible_pixels).raw("}");

    c.integer(f.frame).raw(",").number(f.time).raw(",").integer(o.id).raw(",");
    c.raw(csv_field(o.name)).raw(",").raw(csv_field(o.category)).raw(",").integer(o.class_id);
    for (const std::int64_t b : o.bbox) c.raw(",").integer(b);
    c.raw(",").number(o.visible_pixels).raw(",");
    c.integer(static_cast<std::int64_t>(o.mask_pixels)).raw(",").number(o.unoccluded_pixels);
    c.raw(",").number(o.visible_fraction).raw(o.truncated ? ",1," : ",0,").number(o.range);
    c.raw(",");
    if (std::isfinite(o.nearest_range)) c.number(o.nearest_range);
    c.raw(",").number(o.azimuth).raw(",").number(o.elevation);
    c.raw(o.below_threshold ? ",1\n" : ",0\n");
  }
}

/// A number of a record, NaN for its null (a non-finite figure).
double number_of(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

/// The share of a frame record read back (an earlier run's): the record holds its
/// figures as dump() wrote them, so they read back to the same text.
ShareFrame share_of_record(int frame, const nlohmann::json& r) {
  const nlohmann::json& cam = r.at("camera");
  ShareFrame f{frame,
               number_of(r.at("time")),
               cam.at("width").get<std::int64_t>(),
               cam.at("height").get<std::int64_t>(),
               r.at("file").get<std::string>(),
               r.at("truth_image").get<std::string>(),
               {}};
  for (const nlohmann::json& o : r.at("objects")) {
    ShareObject s;
    s.id = o.at("id").get<std::int64_t>();
    s.class_id = o.at("class_id").get<std::int64_t>();
    s.name = o.at("name").get<std::string>();
    s.category = o.at("class").get<std::string>();
    if (!o.at("bbox").is_null())
      for (int k = 0; k < 4; ++k) s.bbox[k] = o.at("bbox").at(k).get<std::int64_t>();
    s.mask_pixels = o.at("mask_pixels").get<std::uint64_t>();
    s.visible_pixels = number_of(o.at("visible_pixels"));
    s.unoccluded_pixels = number_of(o.at("unoccluded_pixels"));
    s.visible_fraction = number_of(o.at("visible_fraction"));
    s.range = number_of(o.at("range"));
    s.nearest_range = number_of(o.at("nearest_range"));
    s.azimuth = number_of(o.at("azimuth"));
    s.elevation = number_of(o.at("elevation"));
    s.truncated = o.at("truncated").get<bool>();
    s.below_threshold = o.at("below_threshold").get<bool>();
    s.segmentation = o.at("segmentation").dump();
    f.objects.push_back(std::move(s));
  }
  return f;
}

/// The share of a frame just computed; `segmentations` its objects' texts, moved in.
ShareFrame share_of_truth(const FrameSpec& spec, const TruthLegend& legend, const FrameTruth& truth,
                          const std::string& image_file, const std::string& display_file,
                          std::vector<std::string>& segmentations) {
  ShareFrame f{spec.frame, spec.time, truth.ids.width, truth.ids.height, display_file,
               image_file, {}};
  for (std::size_t k = 0; k < truth.objects.size(); ++k) {
    const ObjectTruth& t = truth.objects[k];
    const TruthObject& o = legend.objects[t.id - 1];
    ShareObject s;
    s.id = t.id;
    s.class_id = o.class_id;
    s.name = o.name;
    s.category = o.category;
    if (t.has_mask) std::copy(std::begin(t.bbox), std::end(t.bbox), s.bbox);
    s.mask_pixels = t.mask_pixels;
    s.visible_pixels = t.visible_pixels;
    s.unoccluded_pixels = t.unoccluded_pixels;
    s.visible_fraction = t.visible_fraction;
    s.range = t.range;
    s.nearest_range = t.has_mask ? t.nearest_range : std::numeric_limits<double>::quiet_NaN();
    s.azimuth = t.azimuth;
    s.elevation = t.elevation;
    s.truncated = t.truncated;
    s.below_threshold = t.below_threshold;
    s.segmentation = std::move(segmentations[k]);
    f.objects.push_back(std::move(s));
  }
  return f;
}

}  // namespace

nlohmann::json TruthWriter::write(const Environment& env, const FrameSpec& spec,
                                  const ToneFrame& frame, const std::vector<double>& coverage,
                                  const std::string& display_file) {
  const FrameTruth truth =
      frame_truth(env, legend_, spec.camera, frame.face, frame.depth, coverage, min_pixels_);
  const std::string stem = truth_stem(spec.frame, frame_count_);
  write_truth_image(folder_ / (stem + ".exr"), truth.ids, frame.depth, compression_);
  // The masks' text, the record's largest part, is written once for the record and the
  // sequence files both.
  std::vector<std::string> segmentations = segmentation_texts(truth);
  std::string record =
      frame_truth_text(spec, legend_, truth, stem + ".exr", display_file, segmentations);
  record += '\n';
  write_text_atomically(folder_ / (stem + ".json"), record);
  Share share;
  write_share(share_of_truth(spec, legend_, truth, stem + ".exr", display_file, segmentations),
              static_cast<std::int64_t>(legend_.objects.size()), share.image, share.annotations,
              share.csv);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    shares_[spec.frame] = std::move(share);
  }
  std::size_t below = 0;
  for (const ObjectTruth& t : truth.objects) below += t.below_threshold ? 1 : 0;
  return {{"image", "truth/" + stem + ".exr"},
          {"record", "truth/" + stem + ".json"},
          {"objects_in_view", truth.objects.size()},
          {"below_threshold", below}};
}

void TruthWriter::finish(const std::string& sequence) {
  const nlohmann::json legend = legend_json(legend_);
  std::string images, annotations;
  std::string csv =
      "frame,time,id,name,class,class_id,bbox_x,bbox_y,bbox_w,bbox_h,visible_pixels,"
      "mask_pixels,unoccluded_pixels,visible_fraction,truncated,range,nearest_range,"
      "azimuth,elevation,below_threshold\n";
  const auto objects = static_cast<std::int64_t>(legend_.objects.size());
  const std::lock_guard<std::mutex> lock(mutex_);
  for (int f = 1; f <= frame_count_; ++f) {
    Share read;
    const Share* share = nullptr;
    if (const auto kept = shares_.find(f); kept != shares_.end()) {
      share = &kept->second;
    } else {
      const auto file = folder_ / (truth_stem(f, frame_count_) + ".json");
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) continue;
      std::ifstream in(file);
      const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
      if (r.is_discarded() || !r.is_object()) continue;
      write_share(share_of_record(f, r), objects, read.image, read.annotations, read.csv);
      share = &read;
    }
    images += images.empty() ? "" : ",";
    images += share->image;
    if (!share->annotations.empty()) {
      annotations += annotations.empty() ? "" : ",";
      annotations += share->annotations;
    }
    csv += share->csv;
  }
  nlohmann::json categories = nlohmann::json::array();
  for (const nlohmann::json& c : legend.at("classes"))
    categories.push_back({{"id", c.at("id")}, {"name", c.at("name")}, {"supercategory", "object"}});
  const nlohmann::json info = {
      {"description", "aeoss ground truth of " + sequence},
      {"scene", env_.name},
      {"origin",
       {{"lat", env_.origin.lat}, {"lon", env_.origin.lon}, {"height", env_.origin.height}}},
      {"min_visible_pixels", min_pixels_}};
  // The dump() of {annotations, categories, images, info, objects}, its keys in order,
  // with the two large arrays as the text kept or read of each frame.
  write_text_atomically(folder_ / "legend.json", legend.dump(2) + "\n");
  write_text_atomically(folder_ / "coco.json",
                        "{\"annotations\":[" + annotations +
                            "],\"categories\":" + categories.dump() + ",\"images\":[" + images +
                            "],\"info\":" + info.dump() +
                            ",\"objects\":" + legend.at("objects").dump() + "}\n");
  write_text_atomically(folder_ / "objects.csv", csv);
}

void add_truth_compression_option(CLI::App& command, const std::string& name,
                                  TruthCompression& compression) {
  std::vector<std::string> known;  // sorted, as CLI11 lists them in its message
  for (const auto& entry : names(TruthCompression{})) known.emplace_back(entry.name);
  std::sort(known.begin(), known.end());
  command
      .add_option_function<std::string>(
          name,
          [&compression](const std::string& value) {
            compression = *value_named<TruthCompression>(value);
          },
          "truth EXR compression, all lossless: runs (default: zip from the ids' runs, least "
          "CPU), none, rle, zips, zip, piz (smallest); see docs/ground-truth.md")
      ->check(CLI::IsMember(known));
}

ToneFrame frames_one_to_three(const Environment& env, const FrameSpec& spec, ToneCache& cache,
                              std::vector<double>& coverage) {
  const std::shared_ptr<const SceneTones> tones = cache.get(spec.conditions, spec.render.curvature);
  const View view = build_view(env, *tones, spec.camera, view_options(spec));
  const VideoAssembler vas = assemble(view, spec.camera, spec.render.antialias);
  coverage = part_coverage(vas, view, env.objects.size());
  return expand(vas, view, spec.camera, spec.conditions, spec.render.fog);
}

void setup_truth(CLI::App& app, TruthOptions& o) {
  auto* cmd = app.add_subcommand(
      "truth",
      "ground truth only (object, class and range images, COCO) into OUT/<sequence>/truth/");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--out", o.out, "output folder (default: out)");
  cmd->add_option("--frames", o.frames, "frames: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  add_threads_option(*cmd, o.threads);
  cmd->add_option("--min-pixels", o.min_pixels,
                  "visible pixels under which an object is marked below_threshold (default 4)")
      ->check(CLI::NonNegativeNumber);
  add_truth_compression_option(*cmd, "--compression", o.compression);
  add_quiet_flag(*cmd, o.quiet);
}

void run_truth(const TruthOptions& o) {
  const auto started = steady_clock::now();
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_flight_scene(path);
  check_targets(path, env);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  FrameBatch batch(
      {o.out / path.name, path.frame_count, ImageFormat::png8, o.threads, false, o.quiet, {}},
      frame_specs(path, env, selected));
  batch.create_folders();
  TruthWriter writer(env, batch.directory(), path.frame_count, o.min_pixels, o.compression);
  ToneCache cache(env);
  FrameEnvironments frames(env);
  batch.run([&](std::size_t i, const FrameSpec& spec, nlohmann::json&) {
    const FrameEnvironments::Lease frame_env = frames.lease();
    const Environment& at = frame_env->at(spec.camera);
    std::vector<double> coverage;
    const ToneFrame frame = frames_one_to_three(at, spec, frame_env->tones(cache), coverage);
    writer.write(at, spec, frame, coverage, batch.file(i));
  });
  // Interrupted: the legend, COCO file and table still list every complete frame.
  writer.finish(path.name);
  batch.end();
  if (!o.quiet)
    fmt::print("ground truth of {} frames of {} in {:.1f} s: {}\n", batch.todo().size(), path.name,
               seconds_since(started), (batch.directory() / "truth").string());
}

}  // namespace aeoss
