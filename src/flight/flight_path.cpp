#include "flight/flight_path.hpp"

#include <fmt/format.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>

#include "core/toml_reader.hpp"
#include "flight/attitude.hpp"
#include "flight/sensor_reader.hpp"
#include "flight/solar_position.hpp"
#include "flight/track.hpp"

namespace aeoss {

namespace {

Interpolation read_interpolation(const TomlTable& t) {
  const std::string s = t.string_or("interpolation", "linear");
  if (const std::optional<Interpolation> value = value_named<Interpolation>(s)) return *value;
  t.fail("interpolation",
         "expected \"" + known_names<Interpolation>("\" or \"") + "\", not \"" + s + "\"");
}

FovKey read_fov(const TomlTable& t) {
  const Range angle{0.0, 179.0, true};
  FovKey k;
  k.where = t.location();
  k.horizontal = t.number("horizontal", angle);
  k.vertical = t.number("vertical", angle);
  return k;
}

void read_camera(const TomlTable& t, FlightPath& path, bool keyed_fov) {
  const std::vector<double> res = t.number_array("resolution", {1.0, 16384.0});
  if (res.size() != 2) t.fail("resolution", "expected [width, height]");
  if (res[0] != std::floor(res[0]) || res[1] != std::floor(res[1]))
    t.fail("resolution", "width and height must be whole numbers");
  path.width = static_cast<int>(res[0]);
  path.height = static_cast<int>(res[1]);

  if (keyed_fov && t.has("fov")) t.fail("fov", "give either camera.fov or [[fov]] keys, not both");
  if (!keyed_fov) {
    const TomlTable fov = t.table("fov");
    path.fov.push_back(read_fov(fov));
    fov.finish();
  }

  const int pointings = t.has("look_at") + t.has("along_velocity");
  if (pointings > 1) t.fail("along_velocity", "give either look_at or along_velocity, not both");
  if (auto look = t.optional_table("look_at")) {
    path.look_at_where = t.location("look_at");
    if (look->has("object")) {
      path.pointing = Pointing::look_at_object;
      path.look_at_object = look->string("object");
    } else {
      path.pointing = Pointing::look_at_point;
      path.look_at = read_geodetic(*look, 1.0e6);
    }
    look->finish();
  } else if (auto along = t.optional_table("along_velocity")) {
    path.pointing = Pointing::along_velocity;
    path.look_at_where = t.location("along_velocity");
    path.depression = along->number_or("depression", 0.0, {-90.0, 90.0});
    along->finish();
  } else {
    path.pointing = Pointing::keyed;
    path.look_at_where = t.location();
  }
  path.near = t.number_or("near", 1.0, positive);
  t.finish();
}

template <class Key>
void check_times(const std::vector<Key>& keys, std::string_view name) {
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (!(keys[i].time > keys[i - 1].time))
      throw InputError(keys[i].where, std::string(name) + "[" + std::to_string(i + 1) + "].time",
                       keys[i].time == keys[i - 1].time
                           ? "two keys at the same time"
                           : "times out of order: must increase from one key to the next");
  }
}

void read_waypoints(const TomlTable& root, FlightPath& path) {
  for (const TomlTable& w : root.tables("waypoint")) {
    Waypoint wp;
    wp.where = w.location();
    const bool first = path.waypoints.empty();
    if (w.has("time") && w.has("speed")) w.fail("speed", "give time or speed, not both");
    if (w.has("speed")) {
      if (first) w.fail("speed", "the first waypoint has no leg to fly at a speed; give its time");
    } else if (!first && !w.has("time")) {
      throw InputError(wp.where, w.path("time"), "required key is missing (or give speed)");
    }
    wp.position.lat = w.number("lat", {-90.0, 90.0});
    wp.position.lon = w.number("lon", {-180.0, 180.0});
    if (w.has("height") == w.has("height_above_terrain"))
      throw InputError(wp.where, w.path("height"),
                       "give one of height (ellipsoidal) or height_above_terrain");
    if (w.has("height")) {
      wp.position.height = w.number("height", {-12000.0, 1.0e6});
    } else {
      wp.position.height = w.number("height_above_terrain", {-1000.0, 1.0e6});
      wp.above_terrain = true;
    }
    if (w.has("speed")) {
      const double speed = w.number("speed", positive);
      const Waypoint& prev = path.waypoints.back();
      wp.time = prev.time + geodesic_distance(prev.position, wp.position) / speed;
    } else {
      wp.time = w.number_or("time", 0.0, non_negative);
    }
    w.finish();
    path.waypoints.push_back(wp);
  }
}

void read_track_table(const TomlTable& t, FlightPath& path) {
  const SourceLocation where = t.location("file");
  const std::filesystem::path file = path.file.parent_path() / t.string("file");
  const std::string height = t.string_or("height", "ellipsoidal");
  if (height != "ellipsoidal" && height != "above_terrain")
    t.fail("height", "expected \"ellipsoidal\" or \"above_terrain\", not \"" + height + "\"");
  t.finish();
  const Track track = read_track(file, where);
  const bool kml = file.extension() == ".kml" || file.extension() == ".KML";
  if (kml && t.has("height"))
    t.fail("height", "a KML track's altitudeMode gives its height reference");
  for (const TrackPoint& p : track.points) {
    Waypoint wp;
    wp.time = p.time;
    wp.position = p.position;
    wp.above_terrain = kml ? track.above_terrain : height == "above_terrain";
    wp.where = p.where;
    path.waypoints.push_back(wp);
  }
  if (track.has_start && !path.has_start) {
    path.has_start = true;
    path.start_utc = track.start_utc;
  }
  if (track.has_attitude && path.pointing == Pointing::keyed && path.attitude.empty())
    for (const TrackPoint& p : track.points)
      path.attitude.push_back({p.time, p.attitude, Interpolation::linear, p.where});
}

/// Index i such that keys[i].time <= t < keys[i+1].time, and the fraction between them
/// (eased as the span's key asks); clamped at both ends.
template <class Key>
std::pair<std::size_t, double> bracket(const std::vector<Key>& keys, double t) {
  if (keys.size() == 1 || t <= keys.front().time) return {0, 0.0};
  if (t >= keys.back().time) return {keys.size() - 2, 1.0};
  const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                   [](double v, const Key& k) { return v < k.time; });
  const auto i = static_cast<std::size_t>(it - keys.begin()) - 1;
  double f = (t - keys[i].time) / (keys[i + 1].time - keys[i].time);
  if (keys[i].interpolation == Interpolation::smooth) f = f * f * (3.0 - 2.0 * f);
  return {i, f};
}

double lerp(double a, double b, double f) { return a + (b - a) * f; }

/// Everything about a path that depends on the environment, resolved once.
class Plan {
 public:
  Plan(const FlightPath& path, const Environment& env)
      : path_(path), env_(env), enu_(env.origin.lat, env.origin.lon, env.origin.height) {
    for (const Waypoint& w : path.waypoints) {
      double h = w.position.height;
      if (w.above_terrain) {
        double e, n, u, lat, lon, ground;
        enu_.Forward(w.position.lat, w.position.lon, env.origin.height, e, n, u);
        enu_.Reverse(e, n, env.terrain.height_at(e, n), lat, lon, ground);
        h += ground;
      }
      heights_.push_back(h);
    }
    if (path.pointing == Pointing::look_at_point) {
      enu_.Forward(path.look_at.lat, path.look_at.lon, path.look_at.height, target_.x, target_.y,
                   target_.z);
    } else if (path.pointing == Pointing::look_at_object) {
      const auto it = std::find_if(env.objects.begin(), env.objects.end(),
                                   [&](const Object& o) { return o.name == path.look_at_object; });
      if (it == env.objects.end()) {
        std::string names;
        for (const Object& o : env.objects) names += (names.empty() ? "" : ", ") + o.name;
        throw InputError(
            path.look_at_where, "camera.look_at.object",
            "the scene has no object \"" + path.look_at_object + "\" (it has: " + names + ")");
      }
      target_ = it->centroid;
    }
  }

  Geodetic position(double flight_time) const {
    if (path_.waypoints.size() == 1) {
      Geodetic g = path_.waypoints.front().position;
      g.height = heights_.front();
      return g;
    }
    return path_.route.at(flight_time, heights_);
  }

  dvec3 to_enu(const Geodetic& g) const {
    dvec3 p;
    enu_.Forward(g.lat, g.lon, g.height, p.x, p.y, p.z);
    return p;
  }

  FrameSpec frame(int frame) const;

 private:
  dmat3 pointing(const FrameSpec& spec) const;
  const FlightPath& path_;
  const Environment& env_;
  GeographicLib::LocalCartesian enu_;
  std::vector<double> heights_;
  dvec3 target_{0.0};
};

dmat3 Plan::pointing(const FrameSpec& spec) const {
  const dvec3& at = spec.camera.position;
  switch (path_.pointing) {
    case Pointing::look_at_point:
    case Pointing::look_at_object: {
      const dvec3 to_target = target_ - at;
      if (!(glm::length(to_target) > 1e-3))
        throw InputError(
            path_.look_at_where, "camera.look_at",
            "the look-at point is at the camera's position at frame " + std::to_string(spec.frame));
      return look_along(to_target);
    }
    case Pointing::along_velocity: {
      // Central difference on the flight clock, kept inside the flown span so the
      // direction holds (rather than vanishing) before the first and after the last waypoint.
      const double t0 = path_.waypoints.front().time, t1 = path_.waypoints.back().time;
      const double dt = std::min(0.05, (t1 - t0) / 4.0);
      dvec3 ground(0.0);
      if (dt > 0.0) {
        const double t = std::clamp(spec.flight_time, t0 + dt, t1 - dt);
        const dvec3 d = to_enu(position(t + dt)) - to_enu(position(t - dt));
        ground = dvec3(d.x, d.y, 0.0);
      }
      if (glm::length(ground) < 1e-6)
        throw InputError(
            path_.look_at_where, "camera.along_velocity",
            "the camera does not move over the ground at frame " + std::to_string(spec.frame));
      double heading = std::atan2(ground.x, ground.y) / degrees;
      return axes_from_attitude({heading, -path_.depression, 0.0});
    }
    case Pointing::keyed: {
      const auto [i, f] = bracket(path_.attitude, spec.flight_time);
      const dmat3 a = axes_from_attitude(path_.attitude[i].attitude);
      if (path_.attitude.size() == 1) return a;
      return interpolate_axes(a, axes_from_attitude(path_.attitude[i + 1].attitude), f);
    }
  }
  return dmat3(1.0);
}

FrameSpec Plan::frame(int frame) const {
  FrameSpec spec;
  spec.frame = frame;
  spec.time = (frame - 1) / path_.fps;
  spec.flight_time = spec.time * path_.time_lapse;
  spec.seed = path_.seed;
  spec.sensor = sensor_at(path_.sensor, spec.time);
  spec.render = path_.render;

  spec.geodetic = position(spec.flight_time);
  Camera& cam = spec.camera;
  cam.position = to_enu(spec.geodetic);
  cam.axes = pointing(spec);
  spec.attitude = attitude_from_axes(cam.axes);

  // Not a structured binding: the lambda below uses vf (clang 14, which builds the fuzz
  // targets, cannot capture a structured binding).
  const std::pair<std::size_t, double> fov_at = bracket(path_.fov, spec.flight_time);
  const std::size_t vi = fov_at.first;
  const double vf = fov_at.second;
  const FovKey& va = path_.fov[vi];
  const FovKey& vb = path_.fov[std::min(vi + 1, path_.fov.size() - 1)];
  auto tan_half = [](double deg) { return std::tan(deg * degrees / 2); };
  // Geometric mix of the tangents: a steady zoom rate; exact at the keys.
  auto zoom = [&](double a, double b) {
    if (vf <= 0.0 || a == b) return tan_half(a);
    if (vf >= 1.0) return tan_half(b);
    return std::exp(lerp(std::log(tan_half(a)), std::log(tan_half(b)), vf));
  };
  cam.tan_half_h = zoom(va.horizontal, vb.horizontal);
  cam.tan_half_v = zoom(va.vertical, vb.vertical);
  cam.width = path_.width;
  cam.height = path_.height;
  cam.near = path_.near;

  const auto [ci, cf] = bracket(path_.conditions, spec.flight_time);
  const ConditionKey& p = path_.conditions[ci];
  const ConditionKey& q = path_.conditions[std::min(ci + 1, path_.conditions.size() - 1)];
  Conditions& cond = spec.conditions;
  cond.fog = {lerp(p.fog_tone, q.fog_tone, cf), lerp(p.fog_half_distance, q.fog_half_distance, cf)};
  cond.illumination_strength = lerp(p.strength, q.strength, cf);
  cond.sky_tone = lerp(p.sky_tone, q.sky_tone, cf);
  if (path_.sun) {
    const SolarPosition sun =
        solar_position(path_.start_utc + spec.flight_time, env_.origin.lat, env_.origin.lon);
    cond.illumination = direction_enu(sun.azimuth, sun.elevation);
    double x = std::clamp((sun.elevation + path_.twilight) / (2.0 * path_.twilight), 0.0, 1.0);
    cond.day_night = x * x * (3.0 - 2.0 * x);
  } else {
    cond.day_night = lerp(p.day_night, q.day_night, cf);
    const dvec3 light = direction_enu(p.azimuth, p.elevation) * (1 - cf) +
                        direction_enu(q.azimuth, q.elevation) * cf;
    cond.illumination = glm::length(light) > 1e-12 ? glm::normalize(light) : dvec3(0, 0, 1);
  }
  return spec;
}

}  // namespace

RenderSettings read_render_settings(const TomlTable& t) {
  RenderSettings r;
  r.antialias = t.boolean_or("antialias", r.antialias);
  r.curvature = t.boolean_or("curvature", r.curvature);
  r.resolve_depth = t.boolean_or("resolve_depth", r.resolve_depth);
  r.priority_tree = t.boolean_or("priority_tree", r.priority_tree);
  r.occlusion_culling = t.boolean_or("occlusion_culling", r.occlusion_culling);
  const std::string fog = t.string_or("fog", "exact");
  const std::optional<FogMode> mode = value_named<FogMode>(fog);
  if (!mode)
    t.fail("fog", "unknown fog mode \"" + fog + "\" (known: " + known_names<FogMode>() + ")");
  r.fog = *mode;
  r.min_object_pixels = t.number_or("min_object_pixels", r.min_object_pixels, {0.0, 1e6});
  t.finish();
  return r;
}

std::string sequence_name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > 100)
    return fmt::format("{} characters: at most 100 (it names the output folder)", name.size());
  if (name == "." || name == "..") return "\"" + name + "\" is not a folder name of its own";
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c == '/' || c == '\\')
      return fmt::format("character {} is a path separator: the name is one folder name", i + 1);
    if (c < 0x20 || c == 0x7f)
      return fmt::format("character {} is the control character U+{:04X}", i + 1, c);
  }
  return {};
}
namespace {
Target read_target(const TomlTable& t) {
  Target target;
  target.where = t.location();
  if (t.has("object") && t.has("objects"))
    t.fail("objects", "give either object or objects, not both");
  if (t.has("object"))
    target.objects.push_back({t.string("object"), t.location("object")});
  else if (t.has("objects"))
    target.objects = t.string_array("objects");
  else
    t.fail("objects", "a target names its scene objects: objects = [\"...\"] or object = \"...\"");
  if (target.objects.empty()) t.fail("objects", "names no object");
  target.name = t.string_or("name", target.objects.front().value);
  if (target.name.empty()) t.fail("name", "must not be empty");
  target.critical_dimension = t.number_or("critical_dimension", 0.0, positive);
  if (auto n50 = t.optional_table("n50")) {
    target.n50_detection = n50->number_or("detection", target.n50_detection, positive);
    target.n50_recognition = n50->number_or("recognition", target.n50_recognition, positive);
    target.n50_identification =
        n50->number_or("identification", target.n50_identification, positive);
    n50->finish();
  }
  t.finish();
  return target;
}
}  // namespace

FlightPath read_flight_path(const std::filesystem::path& file) {
  const TomlTable root = read_toml_file(file);
  FlightPath path;
  path.file = file;

  const TomlTable seq = root.table("sequence");
  path.name = seq.string_or("name", file.stem().string());
  if (const std::string problem = sequence_name_problem(path.name); !problem.empty())
    seq.fail("name", problem);
  const std::string scene = seq.string("scene");
  if (scene.empty()) seq.fail("scene", "must name a scene file");
  path.scene = file.parent_path() / scene;
  path.scene_where = seq.location("scene");
  path.fps = seq.number("fps", {0.0, 1000.0, true});
  const double duration = seq.number("duration", positive);
  const double frames = std::round(duration * path.fps);
  if (frames < 1) seq.fail("duration", "the sequence has no frames at this fps");
  if (frames > 1.0e8) seq.fail("duration", "more than 100 000 000 frames");
  path.frame_count = static_cast<int>(frames);
  path.seed = static_cast<std::uint64_t>(seq.integer_or("seed", 1, non_negative));
  path.time_lapse = seq.number_or("time_lapse", 1.0, positive);
  if (seq.has("start")) {
    std::string problem;
    if (!parse_utc_seconds(seq.string("start"), path.start_utc, problem))
      seq.fail("start", problem);
    path.has_start = true;
  }
  const double blend = seq.number_or("blend", -1.0, non_negative);
  const bool blend_given = seq.has("blend");
  seq.finish();

  read_camera(root.table("camera"), path, root.has("fov"));
  path.sensor = read_sensor_schedule(root);
  path.sensor_where = root.location();
  if (root.has("sensor")) {
    const TomlTable sensor = root.table("sensor");
    path.sensor_where = sensor.has("kernel") ? sensor.location("kernel") : sensor.location();
  }
  if (auto render = root.optional_table("render")) path.render = read_render_settings(*render);

  for (const TomlTable& k : root.tables("fov")) {
    FovKey key = read_fov(k);
    key.time = k.number("time", non_negative);
    key.interpolation = read_interpolation(k);
    k.finish();
    path.fov.push_back(key);
  }
  check_times(path.fov, "fov");

  for (const TomlTable& a : root.tables("attitude")) {
    AttitudeKey key;
    key.where = a.location();
    key.time = a.number("time", non_negative);
    key.attitude.heading = a.number("heading", {-360.0, 360.0});
    key.attitude.pitch = a.number("pitch", {-90.0, 90.0});
    key.attitude.roll = a.number_or("roll", 0.0, {-180.0, 180.0});
    key.interpolation = read_interpolation(a);
    a.finish();
    path.attitude.push_back(key);
  }
  if (!path.attitude.empty() && path.pointing != Pointing::keyed)
    throw InputError(
        path.attitude.front().where, "attitude[1]",
        "[[attitude]] keys and camera.look_at or camera.along_velocity exclude each other");
  check_times(path.attitude, "attitude");

  const bool has_track = root.has("track");
  if (has_track && root.has("waypoint"))
    throw InputError(root.location("track"), "track",
                     "give either [track] or [[waypoint]] entries, not both");
  if (auto track = root.optional_table("track")) read_track_table(*track, path);
  read_waypoints(root, path);
  if (path.waypoints.empty())
    throw InputError(root.location(), "waypoint",
                     "at least one [[waypoint]] (or a [track]) is needed");
  if (!has_track) check_times(path.waypoints, "waypoint");
  if (path.pointing == Pointing::keyed && path.attitude.empty())
    throw InputError(path.look_at_where, "camera",
                     "no pointing: give camera.look_at, camera.along_velocity, [[attitude]] keys, "
                     "or a [track] with heading, pitch and roll");
  if (path.pointing == Pointing::along_velocity && path.waypoints.size() < 2)
    throw InputError(path.look_at_where, "camera.along_velocity", "a still camera has no velocity");
  {
    std::vector<double> times;
    std::vector<Geodetic> points;
    for (const Waypoint& w : path.waypoints) {
      times.push_back(w.time);
      points.push_back(w.position);
    }
    path.route = GeodesicPath(std::move(times), points, blend_given ? blend : -1.0);
  }

  if (auto sun = root.optional_table("sun")) {
    path.sun = true;
    path.sun_where = root.location("sun");
    path.twilight = sun->number_or("twilight", 6.0, {0.0, 30.0, true});
    sun->finish();
    if (!path.has_start)
      throw InputError(path.sun_where, "sun",
                       "needs sequence.start, the date and time of the flight clock's zero");
  }

  for (const TomlTable& c : root.tables("condition")) {
    ConditionKey key;
    key.where = c.location();
    key.time = c.number("time", non_negative);
    key.interpolation = read_interpolation(c);
    if (path.sun && c.has("day_night"))
      c.fail("day_night", "comes from the sun's elevation with [sun]; remove it or [sun]");
    if (!path.sun) key.day_night = c.number("day_night", {0.0, 1.0});
    const TomlTable fog = c.table("fog");
    key.fog_tone = fog.number("tone", {0.0, 255.0});
    key.fog_half_distance = fog.number("half_distance", positive);
    fog.finish();
    if (auto light = c.optional_table("illumination")) {
      if (path.sun && (light->has("azimuth") || light->has("elevation")))
        light->fail(light->has("azimuth") ? "azimuth" : "elevation",
                    "comes from the sun's position with [sun]; give only strength");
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
  check_times(path.conditions, "condition");
  for (const TomlTable& t : root.tables("target")) path.targets.push_back(read_target(t));
  root.finish();
  return path;
}

void check_targets(const FlightPath& path, const Environment& env) {
  for (std::size_t i = 0; i < path.targets.size(); ++i)
    for (std::size_t j = 0; j < path.targets[i].objects.size(); ++j) {
      const LocatedString& name = path.targets[i].objects[j];
      const bool found = std::any_of(env.objects.begin(), env.objects.end(), [&](const Object& o) {
        return o.name == name.value && o.layer != Layer::terrain;
      });
      if (!found)
        throw InputError(name.where, fmt::format("target[{}].objects[{}]", i + 1, j),
                         fmt::format("the scene {} has no object \"{}\"", env.name, name.value));
    }
}

FrameSpec frame_spec(const FlightPath& path, const Environment& env, int frame) {
  return Plan(path, env).frame(frame);
}

std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env) {
  std::vector<int> all(static_cast<std::size_t>(path.frame_count));
  for (int f = 1; f <= path.frame_count; ++f) all[static_cast<std::size_t>(f - 1)] = f;
  return frame_specs(path, env, all);
}

std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env,
                                   const std::vector<int>& frames) {
  const Plan plan(path, env);
  std::vector<FrameSpec> out;
  out.reserve(frames.size());
  for (int f : frames) out.push_back(plan.frame(f));
  return out;
}

std::vector<std::string> path_warnings(const FlightPath& path, const Environment& env) {
  std::vector<std::string> out;
  const Plan plan(path, env);
  int first = 0, last = 0;
  double lowest = 0.0;
  std::size_t leg = 0;
  const auto flush = [&] {
    if (first == 0) return;
    const Waypoint& w = path.waypoints[leg];
    const std::string key = w.where.line > 0 && w.where.file == path.file.string()
                                ? "waypoint[" + std::to_string(leg + 1) + "]"
                                : "track sample " + std::to_string(leg + 1);
    const std::string frames =
        first == last ? fmt::format("frame {}", first) : fmt::format("frames {}–{}", first, last);
    out.push_back(
        fmt::format("{}: {}: the camera is below the terrain in {} (at most {:.1f} m below)",
                    w.where.str(), key, frames, lowest));
    first = 0;
  };
  for (int f = 1; f <= path.frame_count; ++f) {
    const double t = (f - 1) / path.fps * path.time_lapse;
    // By height above the ellipsoid, not the local up axis: far from the origin (over
    // the pole of a scene at the equator) the up axis runs thousands of km below the
    // ground while the camera flies above it.
    const Geodetic g = plan.position(t);
    const dvec3 p = plan.to_enu(g);
    const double below = env.terrain.height_at(p.x, p.y) + env.origin.height - g.height;
    if (below > 0.0) {
      if (first == 0) {
        first = f;
        lowest = 0.0;
        const auto it = std::upper_bound(path.waypoints.begin(), path.waypoints.end(), t,
                                         [](double v, const Waypoint& w) { return v < w.time; });
        leg =
            static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - path.waypoints.begin() - 1, 0));
      }
      last = f;
      lowest = std::max(lowest, below);
    } else {
      flush();
    }
  }
  flush();
  return out;
}

}  // namespace aeoss
