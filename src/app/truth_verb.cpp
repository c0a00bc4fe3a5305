#include "app/truth_verb.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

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

nlohmann::json TruthWriter::write(const Environment& env, const FrameSpec& spec,
                                  const ToneFrame& frame, const std::vector<double>& coverage,
                                  const std::string& display_file) const {
  const FrameTruth truth =
      frame_truth(env, legend_, spec.camera, frame.face, frame.depth, coverage, min_pixels_);
  const std::string stem = truth_stem(spec.frame, frame_count_);
  write_truth_image(folder_ / (stem + ".exr"), truth.object, truth.category, frame.depth,
                    compression_);
  write_text_atomically(folder_ / (stem + ".json"),
                        frame_truth_text(spec, legend_, truth, stem + ".exr", display_file) + "\n");
  std::size_t below = 0;
  for (const ObjectTruth& t : truth.objects) below += t.below_threshold ? 1 : 0;
  return {{"image", "truth/" + stem + ".exr"},
          {"record", "truth/" + stem + ".json"},
          {"objects_in_view", truth.objects.size()},
          {"below_threshold", below}};
}

namespace {
/// A CSV field (RFC 4180): as it is, or quoted, with quotes doubled, when it holds a
/// comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

void TruthWriter::finish(const std::string& sequence) const {
  const nlohmann::json legend = legend_json(legend_);
  nlohmann::json images = nlohmann::json::array(), annotations = nlohmann::json::array();
  std::ostringstream csv;
  csv << "frame,time,id,name,class,class_id,bbox_x,bbox_y,bbox_w,bbox_h,visible_pixels,"
         "mask_pixels,unoccluded_pixels,visible_fraction,truncated,range,nearest_range,"
         "azimuth,elevation,below_threshold\n";
  const auto objects = static_cast<long long>(legend_.objects.size());
  for (int f = 1; f <= frame_count_; ++f) {
    const auto file = folder_ / (truth_stem(f, frame_count_) + ".json");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) continue;
    std::ifstream in(file);
    nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    if (r.is_discarded() || !r.is_object()) continue;
    const nlohmann::json& cam = r.at("camera");
    images.push_back({{"id", f},
                      {"file_name", r.at("file")},
                      {"width", cam.at("width")},
                      {"height", cam.at("height")},
                      {"frame", f},
                      {"time", r.at("time")},
                      {"truth_image", r.at("truth_image")}});
    for (nlohmann::json& o : r.at("objects")) {
      const bool has_box = !o.at("bbox").is_null();
      const nlohmann::json box = has_box ? o.at("bbox") : nlohmann::json{0, 0, 0, 0};
      const bool below = o.at("below_threshold").get<bool>();
      const auto id = o.at("id").get<long long>();
      nlohmann::json a = {{"id", (f - 1) * objects + id},
                          {"image_id", f},
                          {"category_id", o.at("class_id")},
                          {"bbox", box},
                          {"area", o.at("mask_pixels")},
                          {"iscrowd", 0},
                          {"object_id", id},
                          {"object", o.at("name")},
                          {"visible_pixels", o.at("visible_pixels")},
                          {"unoccluded_pixels", o.at("unoccluded_pixels")},
                          {"visible_fraction", o.at("visible_fraction")},
                          {"truncated", o.at("truncated")},
                          {"range", o.at("range")},
                          {"below_threshold", below}};
      if (below) a["ignore"] = 1;
      a["segmentation"] = std::move(o.at("segmentation"));  // the largest part: not copied
      annotations.push_back(std::move(a));
      auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string() : v.dump(); };
      csv << f << ',' << r.at("time").dump() << ',' << id << ','
          << csv_field(o.at("name").get<std::string>()) << ','
          << csv_field(o.at("class").get<std::string>()) << ',' << o.at("class_id").dump() << ','
          << box[0].dump() << ',' << box[1].dump() << ',' << box[2].dump() << ',' << box[3].dump()
          << ',' << o.at("visible_pixels").dump() << ',' << o.at("mask_pixels").dump() << ','
          << o.at("unoccluded_pixels").dump() << ',' << o.at("visible_fraction").dump() << ','
          << (o.at("truncated").get<bool>() ? 1 : 0) << ',' << o.at("range").dump() << ','
          << num(o.at("nearest_range")) << ',' << o.at("azimuth").dump() << ','
          << o.at("elevation").dump() << ',' << (below ? 1 : 0) << '\n';
    }
  }
  nlohmann::json categories = nlohmann::json::array();
  for (const nlohmann::json& c : legend.at("classes"))
    categories.push_back({{"id", c.at("id")}, {"name", c.at("name")}, {"supercategory", "object"}});
  nlohmann::json coco = {
      {"info",
       {{"description", "aeoss ground truth of " + sequence},
        {"scene", env_.name},
        {"origin",
         {{"lat", env_.origin.lat}, {"lon", env_.origin.lon}, {"height", env_.origin.height}}},
        {"min_visible_pixels", min_pixels_}}},
      {"categories", categories},
      {"objects", legend.at("objects")}};
  coco["images"] = std::move(images);  // moved, not copied: the sequence's largest arrays
  coco["annotations"] = std::move(annotations);
  write_text_atomically(folder_ / "legend.json", legend.dump(2) + "\n");
  write_text_atomically(folder_ / "coco.json", coco.dump() + "\n");
  write_text_atomically(folder_ / "objects.csv", csv.str());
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
  const TruthWriter writer(env, batch.directory(), path.frame_count, o.min_pixels, o.compression);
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
