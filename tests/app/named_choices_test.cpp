// The tables of named choices (core/named.hpp) and what is derived from them: names
// round-trip, every reader and writer agrees with the table, and the command line's
// help text and messages list every entry.
#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <set>

#include "app/acquire_verb.hpp"
#include "app/batch.hpp"
#include "app/render.hpp"
#include "app/sensor_verb.hpp"
#include "core/error.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "sensor/sensor.hpp"

using namespace aeoss;

namespace {

template <class E>
void round_trips() {
  std::set<std::string_view> seen;
  for (const auto& entry : names(E{})) {
    INFO(entry.name);
    CHECK(seen.insert(entry.name).second);
    CHECK(name_of(entry.value) == entry.name);
    const std::optional<E> back = value_named<E>(entry.name);
    REQUIRE(back);
    CHECK(*back == entry.value);
    CHECK(known_names<E>().find(entry.name) != std::string::npos);
  }
  CHECK(!value_named<E>("no such name"));
}

}  // namespace

TEST_CASE("every table of named choices round-trips", "[app][named]") {
  round_trips<KernelKind>();
  round_trips<NoiseModel>();
  round_trips<NoiseShape>();
  round_trips<Polarity>();
  round_trips<FogMode>();
  round_trips<Interpolation>();
  round_trips<ImageFormat>();
  CHECK(known_names<ImageFormat>() == "png, png16, tiff, exr");
}

TEST_CASE("to_string, the JSON reader and the format helpers follow the tables", "[app][named]") {
  for (const auto& e : kernel_kind_names) CHECK(to_string(e.value) == e.name);
  for (const auto& e : noise_model_names) CHECK(to_string(e.value) == e.name);
  for (const auto& e : noise_shape_names) CHECK(to_string(e.value) == e.name);
  for (const auto& e : polarity_names) CHECK(to_string(e.value) == e.name);
  // Sensor settings through JSON (the manifest, the tape) with every choice.
  for (const auto& model : noise_model_names)
    for (const auto& shape : noise_shape_names)
      for (const auto& polarity : polarity_names) {
        SensorSettings s;
        sensor_preset("flir", s);
        s.noise_model = model.value;
        s.noise_shape = shape.value;
        s.polarity = polarity.value;
        CHECK(sensor_from_json(sensor_json(s)) == s);
      }
  for (const auto& kind : kernel_kind_names) {
    SensorSettings s;
    s.transfer.kind = kind.value;
    s.transfer.gaussian_width_arcmin = s.transfer.gaussian_height_arcmin = 2.0;
    const SensorSettings back = sensor_from_json(sensor_json(s));
    CHECK(back.transfer.kind == kind.value);
  }
  for (const ImageFormatEntry& f : image_formats) {
    INFO(f.name);
    CHECK(parse_image_format(f.name) == f.value);
    CHECK(to_string(f.value) == f.name);
    CHECK(extension(f.value) == f.extension);
    CHECK(frame_number_of(frame_file_name(7, 100, f.value)) == 7);
    CHECK(frame_number_of(frame_file_name(7, 100, f.value), f.extension) == 7);
    CHECK(image_format_option(std::string(f.name)) == f.value);
  }
  CHECK(!frame_number_of("frame_0007.jpg"));
}

TEST_CASE("help text and messages list every format and preset", "[app][named]") {
  CLI::App app;
  RenderOptions render;
  setup_render(app, render);
  SensorOptions sensor;
  setup_sensor(app, sensor);
  AcquireOptions acquire;
  setup_acquire(app, acquire);
  for (const char* verb : {"render", "sensor", "acquire"}) {
    INFO(verb);
    const std::string help = app.get_subcommand(verb)->help();
    CHECK(help.find(": " + known_preset_names()) != std::string::npos);
    for (std::string_view preset : sensor_preset_names())
      CHECK(help.find(std::string(preset)) != std::string::npos);
    if (std::string_view(verb) != "acquire")
      CHECK(help.find("frame format: " + known_names<ImageFormat>() + " (default: png)") !=
            std::string::npos);
  }
  try {
    (void)image_format_option("jpeg");
    FAIL("jpeg is not a format");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == "--format: \"jpeg\" is not one of png, png16, tiff, exr");
  }
  try {
    const SensorChoice choice(std::string("thermal"), {});
    FAIL("thermal is not a preset");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) ==
          "--preset: unknown sensor preset \"thermal\" (known: visual, flir, llltv)");
  }
}
