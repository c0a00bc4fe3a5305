#include "flight/sensor_reader.hpp"

#include <catch2/catch.hpp>

#include "sensor/sensor.hpp"

using namespace aeoss;

namespace {
SensorSchedule schedule(const std::string& text) {
  return read_sensor_schedule(read_toml_text(text, "fp.toml"));
}
std::string error_of(const std::string& text) {
  try {
    schedule(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("the [sensor] table: preset, overrides, every kernel form", "[sensor][reader]") {
  const SensorSchedule s = schedule(R"(
[sensor]
preset = "llltv"
kernel = { gaussian = [2.5, 1.85] }
column_sensitivity = [100, 90]
noise = 12.5
noise_shape = "uniform"
auto_gain = true
auto_gain_window = 9
auto_gain_percentiles = [1, 99]
polarity = "black-hot"
bits = 6
)");
  const SensorSettings& b = s.base;
  CHECK(b.preset == "llltv");
  CHECK(b.noise_model == NoiseModel::signal_dependent);  // from the preset
  CHECK(b.transfer.kind == KernelKind::gaussian);
  CHECK(b.transfer.gaussian_width_arcmin == 2.5);
  CHECK(b.transfer.gaussian_height_arcmin == 1.85);
  CHECK(b.column_gains == std::vector<double>{1.0, 0.9});
  CHECK(b.noise_percent == 12.5);
  CHECK(b.noise_shape == NoiseShape::uniform);
  CHECK(b.auto_gain == AutoGain{true, 9, 1.0, 99.0});
  CHECK(b.polarity == Polarity::black_hot);
  CHECK(b.bits == 6);
  CHECK(schedule("[sensor]\npreset = \"lllltv\"\n").base.preset == "llltv");
  const SensorSettings u =
      schedule("[sensor]\npreset = \"flir\"\nkernel = { uniform = [5, 3] }\n").base;
  CHECK(u.transfer.kind == KernelKind::uniform);
  CHECK(u.transfer.width == 5);
  CHECK(u.transfer.height == 3);
}

TEST_CASE("sensor settings keyed over time", "[sensor][reader]") {
  const SensorSchedule s = schedule(R"(
[sensor]
preset = "flir"
noise = 10
kernel = { gaussian = [2.0, 2.0] }
[[sensor.key]]
time = 2.0
noise = 30
gain = 2.0
bits = 4
kernel = { gaussian = [4.0, 3.0] }
[[sensor.key]]
time = 4.0
polarity = "black-hot"
)");
  REQUIRE(s.keys.size() == 2);
  CHECK(sensor_at(s, 0.0).noise_percent == 10.0);
  const SensorSettings mid = sensor_at(s, 1.0);
  CHECK(mid.noise_percent == Approx(20.0));
  CHECK(mid.gain == Approx(1.5));
  CHECK(mid.bits == 8);  // steps hold the earlier key's value
  CHECK(mid.transfer.gaussian_width_arcmin == Approx(3.0));
  CHECK(mid.transfer.gaussian_height_arcmin == Approx(2.5));
  CHECK(sensor_at(s, 2.0).bits == 4);
  const SensorSettings later = sensor_at(s, 3.0);
  CHECK(later.noise_percent == 30.0);  // the second key keeps the first's settings
  CHECK(later.polarity == Polarity::white_hot);
  CHECK(sensor_at(s, 4.0).polarity == Polarity::black_hot);
  CHECK(sensor_at(s, 100.0).noise_percent == 30.0);
}

TEST_CASE("bad sensor settings are rejected with their location", "[sensor][reader][errors]") {
  CHECK(
      error_of("[sensor]\npreset = \"radar\"\n") ==
      "fp.toml:2:10: sensor.preset: unknown sensor preset \"radar\" (known: visual, flir, llltv)");
  CHECK(error_of(
            "[sensor]\npreset = \"flir\"\nkernel = { width = 4, height = 5, weights = [1] }\n") ==
        "fp.toml:3:20: sensor.kernel.width: kernel width must be odd, from 1 to 99");
  CHECK(error_of("[sensor]\npreset = \"flir\"\nkernel = { width = 3, height = 1, weights = [0, 0, "
                 "0] }\n") ==
        "fp.toml:3:45: sensor.kernel.weights: the weights must have a positive sum (they are "
        "normalized by it)");
  CHECK(error_of("[sensor]\npreset = \"flir\"\nnoise = -1\n") ==
        "fp.toml:3:9: sensor.noise: value -1 is out of range: must be at least 0");
  CHECK(error_of("[sensor]\npreset = \"flir\"\nbits = 17\n")
            .find("fp.toml:3:8: sensor.bits: value 17 is out of range") == 0);
  CHECK(error_of("[sensor]\npreset = \"flir\"\nbits = 0\n").find("fp.toml:3:8: sensor.bits:") == 0);
  CHECK(error_of("[sensor]\npreset = \"flir\"\npolarity = \"green-hot\"\n") ==
        "fp.toml:3:12: sensor.polarity: \"green-hot\" is not one of white-hot, black-hot");
  CHECK(error_of("[sensor]\npreset = \"flir\"\nnoize = 3\n") ==
        "fp.toml:3:1: sensor.noize: unknown key");
  CHECK(
      error_of("[sensor]\npreset = \"flir\"\n[[sensor.key]]\ntime = 1\n[[sensor.key]]\ntime = 1\n")
          .find("sensor.key[2].time: key times must increase") != std::string::npos);
}

TEST_CASE("command-line sensor overrides (--set): TOML values, bare words, located errors",
          "[sensor][reader]") {
  SensorSettings flir;
  REQUIRE(sensor_preset("flir", flir));
  const SensorOverrides o(
      {"noise=40", "polarity=black-hot", "kernel.uniform=[3,3]", "auto_gain=true"});
  const SensorSettings s = o.apply(flir);
  CHECK(s.noise_percent == 40.0);
  CHECK(s.polarity == Polarity::black_hot);
  CHECK(s.transfer.kind == KernelKind::uniform);
  CHECK(s.auto_gain.enabled);
  CHECK(s.line_gains == flir.line_gains);
  auto error = [](const std::string& set) {
    try {
      SensorOverrides{{set}};
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(error("noise=-3") == "--set 1:1:9: noise: value -3 is out of range: must be at least 0");
  CHECK(error("bogus=1") == "--set 1:1:1: bogus: unknown key");
  CHECK(error("noise") == "--set 1: noise: expected key=value (a [sensor] key, e.g. noise=10)");
}
