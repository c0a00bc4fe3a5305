#include "app/path.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "app/pipeline.hpp"
#include "flight/flight_path.hpp"
#include "flight/track.hpp"
#include "output/output.hpp"
#include "scene/scene.hpp"

namespace aeoss {

void setup_path(CLI::App& app, PathOptions& o) {
  auto* cmd = app.add_subcommand("path", "print a flight path's per-frame poses and conditions");
  cmd->add_option("flightpath", o.flightpath, "flight-path file (flightpaths/*.toml)")->required();
  cmd->add_option("--frames", o.frames, "frames: 1-100, 1-100x5, 7,9,20-30 (default: all)");
  auto* csv = cmd->add_flag("--csv", o.csv, "CSV on standard output (the default)");
  auto* json =
      cmd->add_flag("--json", o.json, "JSON on standard output, records as in manifest.json");
  csv->excludes(json);
  cmd->add_option("--kml", o.kml, "write the path as a KML gx:Track to FILE");
}

namespace {

std::string csv_text(const std::vector<FrameSpec>& specs) {
  std::string out =
      "frame,time,flight_time,lat,lon,height,east,north,up,heading,pitch,roll,fov_horizontal,"
      "fov_vertical,day_night,light_east,light_north,light_up,illumination_strength,fog_tone,"
      "fog_half_distance,sky\n";
  for (const FrameSpec& s : specs) {
    const Camera& c = s.camera;
    const Conditions& k = s.conditions;
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.frame, s.time,
        s.flight_time, s.geodetic.lat, s.geodetic.lon, s.geodetic.height, c.position.x,
        c.position.y, c.position.z, s.attitude.heading, s.attitude.pitch, s.attitude.roll,
        2.0 * std::atan(c.tan_half_h) / degrees, 2.0 * std::atan(c.tan_half_v) / degrees,
        k.day_night, k.illumination.x, k.illumination.y, k.illumination.z, k.illumination_strength,
        k.fog.tone, k.fog.half_distance, k.sky_tone);
  }
  return out;
}

}  // namespace

PathOutput path_output(const PathOptions& o) {
  const FlightPath path = read_flight_path(o.flightpath);
  const Environment env = compile_flight_scene(path);
  const std::vector<int> selected = select_frames(o.frames, path.frame_count);
  const std::vector<FrameSpec> specs = frame_specs(path, env, selected);

  PathOutput out;
  out.warnings = path_warnings(path, env);
  if (o.json) {
    nlohmann::json frames = nlohmann::json::array();
    for (const FrameSpec& s : specs) {
      nlohmann::json record = frame_record(s, frame_file_name(s.frame, path.frame_count));
      record["flight_time"] = s.flight_time;
      frames.push_back(std::move(record));
    }
    const nlohmann::json doc = {{"sequence", path.name},
                                {"flightpath", o.flightpath.string()},
                                {"scene", env.name},
                                {"fps", path.fps},
                                {"time_lapse", path.time_lapse},
                                {"frame_count", path.frame_count},
                                {"pattern", frame_file_pattern(path.frame_count)},
                                {"frames", frames}};
    out.text = doc.dump(2) + "\n";
  } else if (o.csv || !o.kml) {
    out.text = csv_text(specs);
  }
  if (o.kml) {
    std::vector<TrackPoint> points;
    for (const FrameSpec& s : specs) points.push_back({s.flight_time, s.geodetic, s.attitude, {}});
    out.kml = track_kml(path.name, points, path.start_utc);
  }
  return out;
}

void run_path(const PathOptions& o) {
  const PathOutput out = path_output(o);
  for (const std::string& w : out.warnings) fmt::print(stderr, "aeoss: warning: {}\n", w);
  if (o.kml) write_text_atomically(*o.kml, out.kml);
  fmt::print("{}", out.text);
}

}  // namespace aeoss
