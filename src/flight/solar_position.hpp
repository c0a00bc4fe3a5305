#pragma once
/// The sun's position for a date, time and place: the NOAA solar calculator's equations
/// (Meeus, "Astronomical Algorithms", ch. 25 low-accuracy solar coordinates and the
/// equation of time of ch. 28), good to about 0.01° in declination for 1900–2100.
///
/// Time is UTC; the difference between UT and dynamical time (about a minute) moves the
/// sun by under 0.001° and is ignored. Elevations are geometric (no refraction).
#include <string>

#include "core/math.hpp"

namespace aeoss {

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 date and time,
/// `YYYY-MM-DDTHH:MM[:SS[.fff]]` followed by `Z` or `±HH:MM`. Returns false on any
/// other text; `problem` then says what is wrong.
bool parse_utc_seconds(const std::string& text, double& seconds, std::string& problem);

/// The ISO 8601 UTC text (`2026-06-21T12:00:00Z`, with milliseconds when not whole) of seconds
/// since 1970-01-01T00:00:00Z.
std::string utc_text(double seconds);

struct SolarPosition {
  double declination = 0.0;       ///< degrees
  double equation_of_time = 0.0;  ///< minutes, apparent minus mean solar time
  double azimuth = 0.0;           ///< degrees clockwise from north
  double elevation = 0.0;         ///< degrees above the horizon
};

/// The sun seen from (lat, lon) in degrees at `utc_seconds` since 1970-01-01T00:00:00Z.
SolarPosition solar_position(double utc_seconds, double lat, double lon);

/// The unit east-north-up vector toward a direction given by azimuth (clockwise from
/// north) and elevation, both in degrees.
dvec3 direction_enu(double azimuth, double elevation);

}  // namespace aeoss
