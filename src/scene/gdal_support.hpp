#pragma once
/// What the GDAL readers of src/scene/ share (internal): GDAL's drivers registered once,
/// GDAL's and PROJ's messages kept off the terminal, and an owning coordinate transform.
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <memory>
#include <mutex>
#include <string>

namespace aeoss::gdal_support {

inline void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

/// Keeps GDAL's and PROJ's messages off the terminal while it lives; `last()` reads the
/// most recent one for an error message.
class QuietGdal {
 public:
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
  static std::string last() {
    const char* m = CPLGetLastErrorMsg();
    return m && *m ? std::string(": ") + m : std::string();
  }
};

struct TransformDeleter {
  void operator()(OGRCoordinateTransformation* t) const {
    OGRCoordinateTransformation::DestroyCT(t);
  }
};
using Transform = std::unique_ptr<OGRCoordinateTransformation, TransformDeleter>;

/// PROJ's transform from `from` to `to`, with or without its ballpark fallback (the two
/// datums taken as the same); null when PROJ has none.
inline Transform make_transform(const OGRSpatialReference& from, const OGRSpatialReference& to,
                                bool ballpark_allowed) {
  OGRCoordinateTransformationOptions options;
  options.SetBallparkAllowed(ballpark_allowed);
  return Transform(OGRCreateCoordinateTransformation(&from, &to, options));
}

/// PROJ's transform from `from` to `to`: an accurate one where PROJ has one; else its
/// ballpark one (which can put points hundreds of metres off), with `ballpark` set; null
/// when PROJ has neither.
inline Transform transform_between(const OGRSpatialReference& from, const OGRSpatialReference& to,
                                   bool& ballpark) {
  // The refused first try's message is no error of the file's: where the second try
  // succeeds, the message from before is put back.
  const CPLErr type = CPLGetLastErrorType();
  const CPLErrorNum number = CPLGetLastErrorNo();
  const std::string message = CPLGetLastErrorMsg();
  ballpark = false;
  if (Transform accurate = make_transform(from, to, false)) return accurate;
  Transform rough = make_transform(from, to, true);
  if (rough) ballpark = true, CPLErrorSetState(type, number, message.c_str());
  return rough;
}

/// The warning for a ballpark transform between a file's CRS and WGS84.
inline std::string ballpark_warning(const OGRSpatialReference& crs) {
  const char* name = crs.GetName();
  return std::string("PROJ knows no accurate transformation between its CRS \"") +
         (name ? name : "?") +
         "\" and WGS84, so positions use a ballpark one that ignores the datum shift (they "
         "may be hundreds of metres off): give the file a CRS with a known datum";
}

}  // namespace aeoss::gdal_support
