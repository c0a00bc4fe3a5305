// aeoss: simulated airborne electro-optical sensor displays. `main` only wires the
// verbs together; each verb's work lives in the aeoss_app library.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "app/acquire_verb.hpp"
#include "app/compare_verb.hpp"
#include "app/compile.hpp"
#include "app/crosscheck.hpp"
#include "app/interrupt.hpp"
#include "app/path.hpp"
#include "app/render.hpp"
#include "app/sensor_verb.hpp"
#include "app/truth_verb.hpp"
#include "app/video.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"

int main(int argc, char** argv) {
  using aeoss::ExitCode;
  aeoss::keep_freed_frame_buffers();
  CLI::App app{"aeoss: simulated FLIR and LLLTV sensor displays along a flight path"};
  app.require_subcommand(1);
  aeoss::RenderOptions render;
  aeoss::setup_render(app, render);
  aeoss::CompileOptions compile;
  aeoss::setup_compile(app, compile);
  aeoss::PathOptions path;
  aeoss::setup_path(app, path);
  aeoss::CrosscheckOptions crosscheck;
  aeoss::setup_crosscheck(app, crosscheck);
  aeoss::SensorOptions sensor;
  aeoss::setup_sensor(app, sensor);
  aeoss::VideoOptions video;
  aeoss::setup_video(app, video);
  aeoss::CompareOptions compare;
  aeoss::setup_compare(app, compare);
  aeoss::TruthOptions truth;
  aeoss::setup_truth(app, truth);
  aeoss::AcquireOptions acquire;
  aeoss::setup_acquire(app, acquire);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : static_cast<int>(ExitCode::usage);
  }
  try {
    if (app.got_subcommand("render")) aeoss::run_render(render);
    if (app.got_subcommand("compile")) aeoss::run_compile(compile);
    if (app.got_subcommand("path")) aeoss::run_path(path);
    if (app.got_subcommand("crosscheck")) aeoss::run_crosscheck(crosscheck);
    if (app.got_subcommand("sensor")) aeoss::run_sensor(sensor);
    if (app.got_subcommand("video")) aeoss::run_video(video);
    if (app.got_subcommand("compare")) aeoss::run_compare(compare);
    if (app.got_subcommand("truth")) aeoss::run_truth(truth);
    if (app.got_subcommand("acquire")) aeoss::run_acquire(acquire);
  } catch (const aeoss::Interrupted& e) {
    fmt::print(stderr, "aeoss: {}\n", e.what());
    return e.exit_code();
  } catch (const aeoss::UsageError& e) {
    fmt::print(stderr, "aeoss: {}\n", e.what());
    return static_cast<int>(ExitCode::usage);
  } catch (const aeoss::InputError& e) {
    fmt::print(stderr, "aeoss: {}\n", e.what());
    return static_cast<int>(ExitCode::input);
  } catch (const aeoss::OutputError& e) {
    fmt::print(stderr, "aeoss: {}\n", e.what());
    return static_cast<int>(ExitCode::output);
  } catch (const std::exception& e) {
    fmt::print(stderr, "aeoss: {}\n", e.what());
    return static_cast<int>(ExitCode::failure);
  }
  return 0;
}
