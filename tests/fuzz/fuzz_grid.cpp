// libFuzzer target: the ESRI ASCII grid reader (`read_esri_grid`), and the heights it
// gives at the grid's corners, far outside it and at non-finite points.
#include <cmath>
#include <limits>

#include "fuzz_support.hpp"
#include "scene/terrain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const auto file = fuzz::write_file("ground.asc", fuzz::as_text(data, size));
  return fuzz::expect_input_error_or_success([&] {
    const Grid grid = read_esri_grid(file);
    const HeightField& f = grid.field;
    const double inf = std::numeric_limits<double>::infinity();
    const double far[] = {f.west, f.south, 0.0,
                          -1e308, 1e308,   2147483647.0,
                          -inf,   inf,     std::numeric_limits<double>::quiet_NaN()};
    double sum = 0.0;
    for (double e : far)
      for (double n : far) sum += f.height_at(e, n);
    (void)sum;
  });
}
