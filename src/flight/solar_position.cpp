#include "flight/solar_position.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace aeoss {

namespace {

/// Days from 1970-01-01 to a proleptic Gregorian civil date (H. Hinnant's algorithm).
long long days_from_civil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

double wrap360(double a) {
  a = std::fmod(a, 360.0);
  return a < 0 ? a + 360.0 : a;
}

}  // namespace

bool parse_utc_seconds(const std::string& text, double& seconds, std::string& problem) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, used = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d%n", &y, &mo, &d, &h, &mi, &used) != 5 ||
      used != 16) {
    problem = "expected an ISO 8601 date and time such as \"2026-06-21T06:00:00Z\"";
    return false;
  }
  std::size_t at = 16;
  double s = 0.0;
  if (at < text.size() && text[at] == ':') {
    std::size_t end = at + 1;
    while (end < text.size() &&
           (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.'))
      ++end;
    if (end == at + 1) {
      problem = "seconds missing after the last ':'";
      return false;
    }
    s = std::strtod(text.substr(at + 1, end - at - 1).c_str(), nullptr);
    at = end;
  }
  double offset_minutes = 0.0;
  const std::string zone = text.substr(at);
  if (zone == "Z" || zone == "z") {
  } else if (zone.size() == 6 && (zone[0] == '+' || zone[0] == '-') && zone[3] == ':' &&
             std::isdigit(static_cast<unsigned char>(zone[1])) &&
             std::isdigit(static_cast<unsigned char>(zone[2])) &&
             std::isdigit(static_cast<unsigned char>(zone[4])) &&
             std::isdigit(static_cast<unsigned char>(zone[5]))) {
    const int oh = (zone[1] - '0') * 10 + (zone[2] - '0');
    const int om = (zone[4] - '0') * 10 + (zone[5] - '0');
    offset_minutes = (zone[0] == '-' ? -1.0 : 1.0) * (oh * 60 + om);
  } else {
    problem = "expected 'Z' or a UTC offset such as '-05:00' after the time";
    return false;
  }
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s >= 61.0) {
    problem = "date or time out of range";
    return false;
  }
  {
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    constexpr int month_days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const int last = month_days[mo - 1] + (mo == 2 && leap ? 1 : 0);
    if (d > last) {
      problem = fmt::format("{:04d}-{:02d} has {} days, not {}", y, mo, last, d);
      return false;
    }
  }
  const auto days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  seconds =
      static_cast<double>(days) * 86400.0 + h * 3600.0 + mi * 60.0 + s - offset_minutes * 60.0;
  return true;
}

std::string utc_text(double seconds) {
  const auto millis = static_cast<long long>(std::llround(seconds * 1000.0));
  long long days = millis / 86400000;
  long long rest = millis % 86400000;
  if (rest < 0) {
    rest += 86400000;
    --days;
  }
  // Civil date from days since 1970-01-01 (inverse of days_from_civil).
  const long long z = days + 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const long long y = static_cast<long long>(yoe) + era * 400 + (m <= 2);
  const long long ms = rest % 1000, s = rest / 1000;
  char buf[48];
  if (ms == 0)
    std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lldZ", y, m, d, s / 3600,
                  s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lld.%03lldZ", y, m, d,
                  s / 3600, s / 60 % 60, s % 60, ms);
  return buf;
}

SolarPosition solar_position(double utc_seconds, double lat, double lon) {
  const double jd = utc_seconds / 86400.0 + 2440587.5;
  const double T = (jd - 2451545.0) / 36525.0;  // Julian centuries from J2000.0
  const double L0 = wrap360(280.46646 + T * (36000.76983 + T * 0.0003032));
  const double M = 357.52911 + T * (35999.05029 - T * 0.0001537);
  const double e = 0.016708634 - T * (0.000042037 + T * 0.0000001267);
  const double Mr = M * degrees;
  const double C = std::sin(Mr) * (1.914602 - T * (0.004817 + T * 0.000014)) +
                   std::sin(2 * Mr) * (0.019993 - T * 0.000101) + std::sin(3 * Mr) * 0.000289;
  const double omega = (125.04 - 1934.136 * T) * degrees;
  const double lambda = (L0 + C - 0.00569 - 0.00478 * std::sin(omega)) * degrees;  // apparent
  const double eps0 =
      23.0 + (26.0 + (21.448 - T * (46.815 + T * (0.00059 - T * 0.001813))) / 60.0) / 60.0;
  const double eps = (eps0 + 0.00256 * std::cos(omega)) * degrees;
  const double decl = std::asin(std::sin(eps) * std::sin(lambda));

  const double y = std::tan(eps / 2) * std::tan(eps / 2);
  const double L0r = L0 * degrees;
  const double eot =
      4.0 / degrees *
      (y * std::sin(2 * L0r) - 2 * e * std::sin(Mr) + 4 * e * y * std::sin(Mr) * std::cos(2 * L0r) -
       0.5 * y * y * std::sin(4 * L0r) - 1.25 * e * e * std::sin(2 * Mr));

  double day_seconds = std::fmod(utc_seconds, 86400.0);
  if (day_seconds < 0) day_seconds += 86400.0;
  const double true_solar_minutes = day_seconds / 60.0 + eot + 4.0 * lon;
  const double hour_angle = (true_solar_minutes / 4.0 - 180.0) * degrees;
  const double phi = lat * degrees;
  const double sin_el =
      std::sin(phi) * std::sin(decl) + std::cos(phi) * std::cos(decl) * std::cos(hour_angle);
  SolarPosition p;
  p.declination = decl / degrees;
  p.equation_of_time = eot;
  p.elevation = std::asin(std::clamp(sin_el, -1.0, 1.0)) / degrees;
  // Azimuth from north, clockwise: the sun is south of an observer at local noon north
  // of the declination (hour angle 0 gives 180°).
  p.azimuth = wrap360(std::atan2(std::sin(hour_angle), std::cos(hour_angle) * std::sin(phi) -
                                                           std::tan(decl) * std::cos(phi)) /
                          degrees +
                      180.0);
  return p;
}

dvec3 direction_enu(double azimuth, double elevation) {
  const double az = azimuth * degrees, el = elevation * degrees;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

}  // namespace aeoss
