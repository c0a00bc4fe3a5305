#include "flight/track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/toml_reader.hpp"
#include "flight/solar_position.hpp"

namespace aeoss {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

struct Field {
  std::string text;
  int column = 1;  ///< 1-based, where the trimmed text starts
};

std::vector<Field> split_csv(const std::string& line) {
  std::vector<Field> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(line.find(',', start), line.size());
    std::size_t a = start, b = comma;
    while (a < b && is_space(line[a])) ++a;
    while (b > a && is_space(line[b - 1])) --b;
    out.push_back({line.substr(a, b - a), static_cast<int>(a) + 1});
    if (comma == line.size()) break;
    start = comma + 1;
  }
  return out;
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

void check_range(double v, double lo, double hi, const SourceLocation& at, const std::string& key) {
  if (v < lo || v > hi)
    throw InputError(at, key,
                     fmt::format("value {} is out of range: must be between {} and {}", v, lo, hi));
}

void check_increasing(const Track& t) {
  for (std::size_t i = 1; i < t.points.size(); ++i)
    if (!(t.points[i].time > t.points[i - 1].time))
      throw InputError(t.points[i].where, "time",
                       t.points[i].time == t.points[i - 1].time
                           ? "two samples at the same time"
                           : "times out of order: must increase from one sample to the next");
  if (t.points.empty()) throw InputError({}, "", "the track has no samples");
}

}  // namespace

Track read_csv_track(const std::filesystem::path& file) {
  const std::string text = read_file_text(file);
  const std::string name = file.string();
  Track track;
  constexpr std::array<const char*, 7> names{"time",    "lat",   "lon", "height",
                                             "heading", "pitch", "roll"};
  std::array<int, 7> index{};
  index.fill(-1);
  bool header = false;
  double first_time = 0.0;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::size_t field_count = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::size_t a = 0;
    while (a < line.size() && is_space(line[a])) ++a;
    if (a == line.size() || line[a] == '#') continue;
    const std::vector<Field> fields = split_csv(line);
    if (!header) {
      header = true;
      field_count = fields.size();
      for (std::size_t c = 0; c < fields.size(); ++c)
        for (std::size_t k = 0; k < names.size(); ++k)
          if (lower(fields[c].text) == names[k]) {
            if (index[k] >= 0)
              throw InputError({name, line_no, fields[c].column}, names[k], "column named twice");
            index[k] = static_cast<int>(c);
          }
      for (std::size_t k = 0; k < 4; ++k)
        if (index[k] < 0)
          throw InputError(
              {name, line_no, 1}, names[k],
              "missing column (needed: time, lat, lon, height; optional: heading, pitch, roll)");
      const int attitude_columns = (index[4] >= 0) + (index[5] >= 0) + (index[6] >= 0);
      if (attitude_columns != 0 && attitude_columns != 3)
        throw InputError({name, line_no, 1},
                         index[4] < 0   ? "heading"
                         : index[5] < 0 ? "pitch"
                                        : "roll",
                         "missing column: heading, pitch and roll come together");
      track.has_attitude = attitude_columns == 3;
      continue;
    }
    if (fields.size() < field_count)
      throw InputError({name, line_no, static_cast<int>(line.size()) + 1}, "",
                       fmt::format("{} fields, the header names {}", fields.size(), field_count));
    std::array<double, 7> v{};
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (index[k] < 0) continue;
      const Field& f = fields[static_cast<std::size_t>(index[k])];
      const SourceLocation at{name, line_no, f.column};
      const auto number = parse_number(f.text);
      if (!number) throw InputError(at, names[k], "\"" + f.text + "\" is not a number");
      v[k] = *number;
    }
    TrackPoint p;
    p.where = {name, line_no, fields[static_cast<std::size_t>(index[0])].column};
    const auto at = [&](std::size_t k) {
      return SourceLocation{name, line_no, fields[static_cast<std::size_t>(index[k])].column};
    };
    check_range(v[1], -90.0, 90.0, at(1), "lat");
    check_range(v[2], -180.0, 180.0, at(2), "lon");
    check_range(v[3], -12000.0, 1.0e6, at(3), "height");
    if (track.points.empty()) first_time = v[0];
    p.time = v[0] - first_time;
    p.position = {v[1], v[2], v[3]};
    if (track.has_attitude) {
      check_range(v[4], -360.0, 360.0, at(4), "heading");
      check_range(v[5], -90.0, 90.0, at(5), "pitch");
      check_range(v[6], -180.0, 180.0, at(6), "roll");
      p.attitude = {v[4], v[5], v[6]};
    }
    track.points.push_back(p);
  }
  if (!header) throw InputError({name}, "", "no header line (time,lat,lon,height,...)");
  if (track.points.empty()) throw InputError({name, line_no, 1}, "", "the track has no samples");
  check_increasing(track);
  return track;
}

namespace {

/// A small scanner over KML text that knows the line and column of every offset.
struct KmlText {
  KmlText(std::string contents, std::string file)
      : text(std::move(contents)), name(std::move(file)) {
    line_starts.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts.push_back(i + 1);
  }
  std::string text;
  std::string name;
  std::vector<std::size_t> line_starts;  ///< offset of each line's first character
  /// Line and column of an offset, by binary search (the track's every sample asks:
  /// a scan from the start made reading quadratic in the samples).
  SourceLocation at(std::size_t offset) const {
    offset = std::min(offset, text.size());
    const auto line = std::upper_bound(line_starts.begin(), line_starts.end(), offset) - 1;
    return {name, static_cast<int>(line - line_starts.begin()) + 1,
            static_cast<int>(offset - *line) + 1};
  }
  /// Contents of every <tag>...</tag> in [from, to), with the offsets of the contents.
  std::vector<std::pair<std::string, std::size_t>> all(const std::string& tag, std::size_t from,
                                                       std::size_t to) const {
    std::vector<std::pair<std::string, std::size_t>> out;
    const std::string open = "<" + tag + ">", close = "</" + tag + ">";
    std::size_t p = text.find(open, from);
    while (p != std::string::npos && p < to) {
      const std::size_t start = p + open.size();
      const std::size_t end = text.find(close, start);
      if (end == std::string::npos || end > to)
        throw InputError(at(p), tag, "element is not closed");
      out.emplace_back(text.substr(start, end - start), start);
      p = text.find(open, end);
    }
    return out;
  }
};

std::vector<std::pair<double, int>> numbers_in(const std::string& s) {
  std::vector<std::pair<double, int>> out;  // value, offset; NaN for text that is no number
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ',')) ++i;
    if (i == s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j])) && s[j] != ',') ++j;
    const auto v = parse_number(s.substr(i, j - i));
    out.emplace_back(v ? *v : std::nan(""), static_cast<int>(i));
    i = j;
  }
  return out;
}

}  // namespace

Track read_kml_track(const std::filesystem::path& file) {
  const KmlText kml{read_file_text(file), file.string()};
  const std::size_t begin = kml.text.find("<gx:Track");
  if (begin == std::string::npos)
    throw InputError({kml.name}, "gx:Track", "no <gx:Track> in the file");
  const std::size_t end = kml.text.find("</gx:Track>", begin);
  if (end == std::string::npos)
    throw InputError(kml.at(begin), "gx:Track", "element is not closed");

  Track track;
  auto mode = kml.all("altitudeMode", begin, end);
  if (mode.empty()) mode = kml.all("gx:altitudeMode", begin, end);
  std::string altitude_mode = mode.empty() ? "clampToGround" : mode.front().first;
  const bool clamp = altitude_mode == "clampToGround" || altitude_mode == "clampToSeaFloor";
  if (!clamp && altitude_mode != "absolute" && altitude_mode != "relativeToGround" &&
      altitude_mode != "relativeToSeaFloor")
    throw InputError(kml.at(mode.front().second), "altitudeMode",
                     "unknown altitude mode \"" + altitude_mode + "\"");
  track.above_terrain = altitude_mode != "absolute";

  const auto whens = kml.all("when", begin, end);
  const auto coords = kml.all("gx:coord", begin, end);
  const auto angles = kml.all("gx:angles", begin, end);
  if (whens.size() != coords.size())
    throw InputError(
        kml.at(begin), "gx:Track",
        fmt::format("{} <when> but {} <gx:coord> elements", whens.size(), coords.size()));
  if (!angles.empty() && angles.size() != whens.size())
    throw InputError(
        kml.at(begin), "gx:angles",
        fmt::format("{} <gx:angles> for {} <when> elements", angles.size(), whens.size()));
  track.has_attitude = !angles.empty();
  if (whens.empty()) throw InputError(kml.at(begin), "gx:Track", "the track has no samples");

  for (std::size_t i = 0; i < whens.size(); ++i) {
    TrackPoint p;
    p.where = kml.at(whens[i].second);
    double utc = 0.0;
    std::string problem;
    std::string when = whens[i].first;
    while (!when.empty() && std::isspace(static_cast<unsigned char>(when.back()))) when.pop_back();
    while (!when.empty() && std::isspace(static_cast<unsigned char>(when.front())))
      when.erase(0, 1);
    if (!parse_utc_seconds(when, utc, problem)) throw InputError(p.where, "when", problem);
    if (i == 0) {
      track.has_start = true;
      track.start_utc = utc;
    }
    p.time = utc - track.start_utc;
    const auto c = numbers_in(coords[i].first);
    const auto where_c = [&](std::size_t k) {
      return kml.at(coords[i].second + static_cast<std::size_t>(k < c.size() ? c[k].second : 0));
    };
    if (c.size() < 2 || c.size() > 3)
      throw InputError(where_c(0), "gx:coord", "expected \"longitude latitude altitude\"");
    for (std::size_t k = 0; k < c.size(); ++k)
      if (std::isnan(c[k].first)) throw InputError(where_c(k), "gx:coord", "not a number");
    check_range(c[0].first, -180.0, 180.0, where_c(0), "gx:coord longitude");
    check_range(c[1].first, -90.0, 90.0, where_c(1), "gx:coord latitude");
    const double altitude = c.size() == 3 && !clamp ? c[2].first : 0.0;
    check_range(altitude, -12000.0, 1.0e6, where_c(2), "gx:coord altitude");
    p.position = {c[1].first, c[0].first, altitude};
    if (track.has_attitude) {
      const auto a = numbers_in(angles[i].first);
      const SourceLocation wa = kml.at(angles[i].second);
      if (a.size() != 3) throw InputError(wa, "gx:angles", "expected \"heading tilt roll\"");
      for (const auto& [v, off] : a)
        if (std::isnan(v))
          throw InputError(kml.at(angles[i].second + static_cast<std::size_t>(off)), "gx:angles",
                           "not a number");
      check_range(a[0].first, -360.0, 360.0, wa, "gx:angles heading");
      check_range(a[1].first, -90.0, 90.0, wa, "gx:angles tilt");
      check_range(a[2].first, -180.0, 180.0, wa, "gx:angles roll");
      p.attitude = {a[0].first, a[1].first, a[2].first};
    }
    track.points.push_back(p);
  }
  check_increasing(track);
  return track;
}

Track read_track(const std::filesystem::path& file, const SourceLocation& where) {
  if (std::error_code ec; !std::filesystem::is_regular_file(file, ec))
    throw InputError(where, "track.file", "cannot open track file " + file.string());
  const std::string ext = lower(file.extension().string());
  if (ext == ".csv") return read_csv_track(file);
  if (ext == ".kml") return read_kml_track(file);
  throw InputError(where, "track.file",
                   "expected a .csv or .kml file, not \"" + file.string() + "\"");
}

std::string track_kml(const std::string& title, const std::vector<TrackPoint>& points,
                      double start_utc) {
  std::string name;
  for (char c : title) {
    if (c == '&')
      name += "&amp;";
    else if (c == '<')
      name += "&lt;";
    else if (c == '>')
      name += "&gt;";
    else
      name += c;
  }
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out +=
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\" "
      "xmlns:gx=\"http://www.google.com/kml/ext/2.2\">\n";
  out += "<Document>\n<name>" + name + "</name>\n";
  out += "<Placemark>\n<name>" + name +
         " (track)</name>\n<gx:Track>\n<altitudeMode>absolute</altitudeMode>\n";
  for (const TrackPoint& p : points) out += "<when>" + utc_text(start_utc + p.time) + "</when>\n";
  for (const TrackPoint& p : points)
    out += fmt::format("<gx:coord>{:.10f} {:.10f} {:.4f}</gx:coord>\n", p.position.lon,
                       p.position.lat, p.position.height);
  for (const TrackPoint& p : points)
    out += fmt::format("<gx:angles>{:.6f} {:.6f} {:.6f}</gx:angles>\n", p.attitude.heading,
                       p.attitude.pitch, p.attitude.roll);
  out += "</gx:Track>\n</Placemark>\n";
  out += "<Placemark>\n<name>" + name +
         " (line)</name>\n<LineString>\n<altitudeMode>absolute</altitudeMode>\n<coordinates>\n";
  for (const TrackPoint& p : points)
    out +=
        fmt::format("{:.10f},{:.10f},{:.4f}\n", p.position.lon, p.position.lat, p.position.height);
  out += "</coordinates>\n</LineString>\n</Placemark>\n</Document>\n</kml>\n";
  return out;
}

}  // namespace aeoss
