// libFuzzer target: the flight-path reader (`read_flight_path`, with its `[sensor]`,
// `[render]` and `[track]` parts), then the first and last frames' specifications over a
// fixed grid scene. Beside the input (flight.toml) lie the companions of tests/fuzz/data/
// (log.csv, log.kml, scene.toml's grid), so a path may name them.
#include "flight/flight_path.hpp"
#include "fuzz_support.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  fuzz::copy_companions();
  static const Environment env = compile_scene(fuzz::scratch() / "fixed-scene.toml");
  const auto file = fuzz::write_file("flight.toml", fuzz::as_text(data, size));
  return fuzz::expect_input_error_or_success([&] {
    const FlightPath path = read_flight_path(file);
    check_targets(path, env);
    (void)frame_spec(path, env, 1);
    (void)frame_spec(path, env, path.frame_count);
  });
}
