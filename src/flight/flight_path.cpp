#include "flight/flight_path.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>

#include "core/toml_reader.hpp"
#include "flight/sensor_reader.hpp"

namespace aeoss {

namespace {

Geodetic read_geodetic(const TomlTable& t) {
  Geodetic g;
  g.lat = t.number("lat", {-90.0, 90.0});
  g.lon = t.number("lon", {-180.0, 180.0});
  g.height = t.number("height", {-12000.0, 1.0e6});
  return g;
}

void read_camera(const TomlTable& t, FlightPath& path) {
  const std::vector<double> res = t.number_array("resolution", {1.0, 16384.0});
  if (res.size() != 2) t.fail("resolution", "expected [width, height]");
  if (res[0] != std::floor(res[0]) || res[1] != std::floor(res[1]))
    t.fail("resolution", "width and height must be whole numbers");
  path.width = static_cast<int>(res[0]);
  path.height = static_cast<int>(res[1]);

  const TomlTable fov = t.table("fov");
  const Range angle{0.0, 179.0, true};
  path.fov_horizontal = fov.number("horizontal", angle);
  path.fov_vertical = fov.number("vertical", angle);
  fov.finish();

  const TomlTable look = t.table("look_at");
  path.look_at = read_geodetic(look);
  path.look_at_where = t.location("look_at");
  look.finish();
  path.near = t.number_or("near", 1.0, positive);
  t.finish();
}

template <class Key>
void check_times(const std::vector<Key>& keys, const TomlTable& root, std::string_view name) {
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (!(keys[i].time > keys[i - 1].time))
      throw InputError(keys[i].where, std::string(name) + "[" + std::to_string(i + 1) + "].time",
                       keys[i].time == keys[i - 1].time
                           ? "two keys at the same time"
                           : "times out of order: must increase from one key to the next");
  }
  (void)root;
}

/// Index i such that keys[i].time <= t < keys[i+1].time, and the fraction between them;
/// clamped at both ends.
template <class Key>
std::pair<std::size_t, double> bracket(const std::vector<Key>& keys, double t) {
  if (keys.size() == 1 || t <= keys.front().time) return {0, 0.0};
  if (t >= keys.back().time) return {keys.size() - 2, 1.0};
  const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                   [](double v, const Key& k) { return v < k.time; });
  const auto i = static_cast<std::size_t>(it - keys.begin()) - 1;
  return {i, (t - keys[i].time) / (keys[i + 1].time - keys[i].time)};
}

double lerp(double a, double b, double f) { return a + (b - a) * f; }

dvec3 direction(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * degrees, el = elevation_deg * degrees;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

}  // namespace

FlightPath read_flight_path(const std::filesystem::path& file) {
  const TomlTable root = read_toml_file(file);
  FlightPath path;
  path.file = file;

  const TomlTable seq = root.table("sequence");
  path.name = seq.string_or("name", file.stem().string());
  if (path.name.empty() || path.name.find_first_of("/\\") != std::string::npos)
    seq.fail("name", "must be a non-empty name without slashes");
  path.scene = file.parent_path() / seq.string("scene");
  path.fps = seq.number("fps", {0.0, 1000.0, true});
  const double duration = seq.number("duration", positive);
  path.frame_count = static_cast<int>(std::lround(duration * path.fps));
  if (path.frame_count < 1) seq.fail("duration", "the sequence has no frames at this fps");
  path.seed = static_cast<std::uint64_t>(seq.integer_or("seed", 1, non_negative));
  seq.finish();

  read_camera(root.table("camera"), path);
  path.sensor = read_sensor_schedule(root);

  for (const TomlTable& w : root.tables("waypoint")) {
    Waypoint wp;
    wp.where = w.location();
    wp.time = w.number("time", non_negative);
    wp.position = read_geodetic(w);
    w.finish();
    path.waypoints.push_back(wp);
  }
  if (path.waypoints.size() < 2)
    throw InputError(root.location(), "waypoint", "at least two [[waypoint]] entries are needed");
  check_times(path.waypoints, root, "waypoint");

  for (const TomlTable& c : root.tables("condition")) {
    ConditionKey key;
    key.where = c.location();
    key.time = c.number("time", non_negative);
    key.day_night = c.number("day_night", {0.0, 1.0});
    const TomlTable fog = c.table("fog");
    key.fog_tone = fog.number("tone", {0.0, 255.0});
    key.fog_half_distance = fog.number("half_distance", positive);
    fog.finish();
    if (auto light = c.optional_table("illumination")) {
      key.azimuth = light->number_or("azimuth", key.azimuth, {-360.0, 360.0});
      key.elevation = light->number_or("elevation", key.elevation, {-90.0, 90.0});
      key.strength = light->number_or("strength", key.strength, {0.0, 1.0});
      light->finish();
    }
    key.sky_tone = c.number_or("sky", key.fog_tone, {0.0, 255.0});
    c.finish();
    path.conditions.push_back(key);
  }
  if (path.conditions.empty())
    throw InputError(root.location(), "condition", "at least one [[condition]] entry is needed");
  check_times(path.conditions, root, "condition");
  root.finish();
  return path;
}

FrameSpec frame_spec(const FlightPath& path, const Environment& env, int frame) {
  FrameSpec spec;
  spec.frame = frame;
  spec.time = (frame - 1) / path.fps;
  spec.seed = path.seed;
  spec.sensor = sensor_at(path.sensor, spec.time);

  const auto [wi, wf] = bracket(path.waypoints, spec.time);
  const Geodetic& a = path.waypoints[wi].position;
  const Geodetic& b = path.waypoints[wi + 1].position;
  spec.geodetic = {lerp(a.lat, b.lat, wf), lerp(a.lon, b.lon, wf), lerp(a.height, b.height, wf)};

  const GeographicLib::LocalCartesian enu(env.origin.lat, env.origin.lon, env.origin.height);
  Camera& cam = spec.camera;
  enu.Forward(spec.geodetic.lat, spec.geodetic.lon, spec.geodetic.height, cam.position.x,
              cam.position.y, cam.position.z);
  dvec3 target;
  enu.Forward(path.look_at.lat, path.look_at.lon, path.look_at.height, target.x, target.y,
              target.z);

  const dvec3 to_target = target - cam.position;
  const double range = glm::length(to_target);
  if (!(range > 1e-3))
    throw InputError(path.look_at_where, "camera.look_at",
                     "the look-at point is at the camera's position at frame " +
                         std::to_string(frame));
  // Station point axes: u along the boresight, v to the right, w up (no roll).
  const dvec3 u = to_target / range;
  dvec3 v = glm::cross(u, dvec3(0.0, 0.0, 1.0));
  if (glm::length(v) < 1e-9) v = dvec3(1.0, 0.0, 0.0);  // looking straight down or up: v east
  v = glm::normalize(v);
  const dvec3 w = glm::cross(v, u);
  cam.axes = dmat3(u, v, w);
  cam.tan_half_h = std::tan(path.fov_horizontal * degrees / 2);
  cam.tan_half_v = std::tan(path.fov_vertical * degrees / 2);
  cam.width = path.width;
  cam.height = path.height;
  cam.near = path.near;
  double heading = std::atan2(u.x, u.y) / degrees;
  if (heading < 0.0) heading += 360.0;
  spec.attitude = {heading, std::asin(std::clamp(u.z, -1.0, 1.0)) / degrees, 0.0};

  const auto [ci, cf] = bracket(path.conditions, spec.time);
  const ConditionKey& p = path.conditions[ci];
  const ConditionKey& q = path.conditions[std::min(ci + 1, path.conditions.size() - 1)];
  Conditions& cond = spec.conditions;
  cond.day_night = lerp(p.day_night, q.day_night, cf);
  cond.fog = {lerp(p.fog_tone, q.fog_tone, cf), lerp(p.fog_half_distance, q.fog_half_distance, cf)};
  const dvec3 light = direction(p.azimuth, p.elevation) * (1 - cf) +
                      direction(q.azimuth, q.elevation) * cf;
  cond.illumination = glm::length(light) > 1e-12 ? glm::normalize(light) : dvec3(0, 0, 1);
  cond.illumination_strength = lerp(p.strength, q.strength, cf);
  cond.sky_tone = lerp(p.sky_tone, q.sky_tone, cf);
  return spec;
}

std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env) {
  std::vector<FrameSpec> out;
  out.reserve(static_cast<std::size_t>(path.frame_count));
  for (int f = 1; f <= path.frame_count; ++f) out.push_back(frame_spec(path, env, f));
  return out;
}

}  // namespace aeoss
