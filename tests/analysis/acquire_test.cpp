// Target acquisition: the probability function, the MTF, pixels across a target,
// target declarations.
#include "analysis/acquire.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "../test_util.hpp"
#include "analysis/mtf.hpp"
#include "app/truth_verb.hpp"
#include "flight/flight_path.hpp"
#include "scenes.hpp"
#include "sensor/kernel.hpp"

using namespace aeoss;

TEST_CASE("the target transfer probability function", "[acquire]") {
  for (double n50 : {1.0, 4.0, 6.4}) CHECK(ttpf(n50, n50) == Approx(0.5).epsilon(1e-12));
  // x = 2: E = 2.7 + 1.4 = 4.1.
  CHECK(ttpf(8.0, 4.0) == Approx(std::pow(2.0, 4.1) / (1.0 + std::pow(2.0, 4.1))).epsilon(1e-12));
  CHECK(ttpf(2.0, 4.0) == Approx(std::pow(0.5, 3.05) / (1.0 + std::pow(0.5, 3.05))).epsilon(1e-12));
  CHECK(ttpf(0.0, 4.0) == 0.0);
  double last = 0.0;
  for (double n = 0.1; n < 30.0; n += 0.1) {
    REQUIRE(ttpf(n, 4.0) > last);
    last = ttpf(n, 4.0);
  }
}

TEST_CASE("the MTF of a uniform kernel is the sampled sinc", "[mtf]") {
  TransferFunction t;
  t.kind = KernelKind::uniform;
  t.width = 5;
  t.height = 3;
  const Kernel k = make_kernel(t, {0.375, 0.375});
  auto sinc = [](double f, int n) {
    return f == 0.0 ? 1.0 : std::abs(std::sin(M_PI * f * n) / (n * std::sin(M_PI * f)));
  };
  for (double f = 0.0; f <= 0.5; f += 0.01) {
    CHECK(kernel_mtf(k, f, true) == Approx(sinc(f, 5)).margin(1e-7));
    CHECK(kernel_mtf(k, f, false) == Approx(sinc(f, 3)).margin(1e-7));
  }
  const MtfCurve c = mtf_curve(k, {0.375, 0.375});
  CHECK(c.nyquist_h == Approx(0.2).margin(1e-7));  // 1/5
  CHECK(c.nyquist_v == Approx(1.0 / 3.0).margin(1e-7));
  CHECK(c.element_mrad_h == Approx(0.375 / 60.0 * M_PI / 180.0 * 1000.0));
  // The seed's 5×5 weights: below 1 away from zero, 1 at zero.
  const Kernel seed = kernel_from_weights(5, 5, std::vector<double>(25, 1.0));
  CHECK(kernel_mtf(seed, 0.0, true) == Approx(1.0));
}

TEST_CASE("pixels across a target at a known range match the angle it subtends", "[acquire]") {
  // A plate 4 m wide and 3 m high facing the camera 400 m away (a box 0.2 m deep).
  const Environment env = test::scene(R"(
[[object]]
model = "box_building"
name = "plate"
at = { east = 0, north = 400.1 }
size = { length = 0.2, width = 4, height = 3 }
)");
  const TruthLegend legend = make_legend(env);
  const FrameSpec spec = test::looking_north({0, 0, 1.5}, 640, 480, 4.0, 3.0);
  const double fx = 320.0 / spec.camera.tan_half_h, fy = 240.0 / spec.camera.tan_half_v;
  const double across = 4.0 / 400.0 * fx, down = 3.0 / 400.0 * fy;  // pixels, exactly
  const Footprint print = footprint(env, legend.objects[1].parts, spec.camera);
  REQUIRE(legend.objects[1].name == "plate");
  CHECK(print.pixels == Approx(across * down).epsilon(1e-9));
  ToneCache cache(env);
  std::vector<double> coverage;
  const ToneFrame frame = frames_one_to_three(env, spec, cache, coverage);
  AcquireTarget target;
  target.ids = {2};
  const AcquireSample s = measure_target(env, legend, target, spec, frame.tone, frame.face);
  CHECK(s.critical_elements == Approx(std::sqrt(across * down)).epsilon(1e-9));
  CHECK(s.range == Approx(std::hypot(400.1, 0.0)).epsilon(1e-6));
  // The given critical dimension: 4 m at 400.1 m over the element's angle.
  target.critical_dimension = 4.0;
  const AcquireSample g = measure_target(env, legend, target, spec, frame.tone, frame.face);
  const double element = (4.0 / 640.0 + 3.0 / 480.0) / 2.0 * degrees;
  CHECK(g.critical_elements == Approx(4.0 / (400.1 * element)).epsilon(1e-9));
  CHECK(g.nyquist_cycles == Approx(g.critical_elements / 2.0));
  // No noise and no blur: the contrast resolves to Nyquist.
  CHECK(g.resolvable_frequency == Approx(0.5));
  CHECK(g.cycles == Approx(g.critical_elements / 2.0));
  CHECK(g.target_pixels > 0);
  CHECK(g.contrast > 10.0);
}

TEST_CASE("resolvable frequency falls with noise and contrast", "[acquire]") {
  const auto flat = [](double) { return 1.0; };
  CHECK(resolvable_frequency(50, 0, 1, 20, 3, 3, flat) == 0.5);
  CHECK(resolvable_frequency(0.5, 0, 1, 20, 3, 3, flat) == 0.0);  // under one display level
  // A Gaussian-like MTF: the limit is where 50·M(f)·√(20/(2f)·3)/σ = 3.
  const auto m = [](double f) { return std::exp(-10.0 * f * f); };
  const double f = resolvable_frequency(50, 40, 1, 20, 3, 3, m);
  CHECK(50 * m(f) * std::sqrt(20 / (2 * f) * 3) / 40 == Approx(3.0).epsilon(1e-6));
  CHECK(resolvable_frequency(50, 80, 1, 20, 3, 3, m) < f);
}

namespace {
std::filesystem::path write_path(const std::filesystem::path& dir, const std::string& target) {
  std::ofstream(dir / "scene.toml") << test::scene_text(test::box_text("hall", 0, 100, 4, 10, 4));
  std::ofstream(dir / "path.toml")
      << test::path_text("hall", 0.2, 64, 48, 12.0, 9.0, {{0.0, 29.999, -86.0, 20.0}}) + target;
  return dir / "path.toml";
}
}  // namespace

TEST_CASE("bad target declarations are located errors", "[acquire]") {
  const auto dir = test::scratch_dir("targets");
  const Environment env = compile_scene(write_path(dir, "").parent_path() / "scene.toml");
  {
    const FlightPath ok = read_flight_path(write_path(dir, "[[target]]\nobjects = [\"hall\"]\n"));
    REQUIRE(ok.targets.size() == 1);
    CHECK(ok.targets[0].name == "hall");
    CHECK(ok.targets[0].n50_recognition == 4.0);
    CHECK_NOTHROW(check_targets(ok, env));
  }
  {
    // Line 21 of the file: `objects = ["hall", "nope"]`; "nope" starts at column 20.
    const FlightPath path =
        read_flight_path(write_path(dir, "[[target]]\nobjects = [\"hall\", \"nope\"]\n"));
    try {
      check_targets(path, env);
      FAIL("an unknown object was accepted");
    } catch (const InputError& e) {
      CHECK(e.where().line == 21);
      CHECK(e.where().column == 20);
      CHECK(e.key() == "target[1].objects[1]");
      CHECK(std::string(e.what()).find("nope") != std::string::npos);
    }
  }
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"[[target]]\nobject = \"hall\"\ncritical_dimension = -2.0\n", "critical_dimension"},
           {"[[target]]\nobject = \"hall\"\nn50 = { recognition = -4.0 }\n", "recognition"},
           {"[[target]]\nname = \"t\"\n", "objects"},
           {"[[target]]\nobject = \"hall\"\ncolour = 3\n", "colour"}}) {
    try {
      (void)read_flight_path(write_path(dir, text));
      FAIL("accepted: " << text);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(e.where().line >= 20);
      CHECK(e.where().file.find("path.toml") != std::string::npos);
      CHECK(e.key().find(key) != std::string::npos);
    }
  }
  std::filesystem::remove_all(dir);
}
