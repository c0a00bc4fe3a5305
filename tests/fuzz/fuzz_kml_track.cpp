// libFuzzer target: the KML flight-data reader (`read_kml_track`).
#include "flight/track.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const auto file = fuzz::write_file("log.kml", fuzz::as_text(data, size));
  return fuzz::expect_input_error_or_success([&] { (void)read_kml_track(file); });
}
