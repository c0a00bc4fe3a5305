#include "app/batch.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "../test_util.hpp"
#include "app/compare_verb.hpp"
#include "app/pipeline.hpp"
#include "app/render.hpp"
#include "app/sensor_verb.hpp"
#include "app/video.hpp"
#include "core/error.hpp"
#include "flight/flight_path.hpp"
#include "output/image_codec.hpp"
#include "output/output.hpp"
#include "output/tape.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

// For the sanitizer build: OpenImageIO 2.4 keeps a copy of a reader's last error in
// storage it never frees, and the resume tests decode truncated frames on purpose.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:OpenImageIO_v2_4::ImageInput::geterror\n";
}

namespace {

std::filesystem::path tiny() { return test::source_dir() / "tests/cases/tiny/fly-in.toml"; }

std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

RenderOptions render_options(const std::string& scratch) {
  RenderOptions o;
  o.flightpath = tiny();
  o.out = test::scratch_dir(scratch);
  o.quiet = true;
  return o;
}

void same_frames(const std::filesystem::path& a, const std::filesystem::path& b,
                 const std::vector<int>& frames, const std::string& ext = ".png") {
  for (int f : frames) {
    const std::string name = "frame_000" + std::to_string(f) + ext;
    INFO(name);
    REQUIRE(std::filesystem::exists(a / name));
    CHECK(bytes(a / name) == bytes(b / name));
  }
}

}  // namespace

TEST_CASE("the tape holds Frame 3's tones, depth, face ids and the exact frame specification",
          "[app][tape]") {
  RenderOptions o = render_options("tape");
  o.tape = true;
  const auto dir = run_render(o).directory;
  const FlightPath path = read_flight_path(tiny());
  const Environment env = compile_scene(path.scene);
  for (int f : {1, 4, 6}) {
    const FrameSpec spec = frame_spec(path, env, f);
    const RenderedFrame frame = render_frame(env, spec);
    const TapeFrame t = read_tape_frame(dir / "tape" / tape_file_name(f, 6));
    CHECK(frame_spec_json(t.spec) == frame_spec_json(spec));
    CHECK(t.spec.camera.axes == spec.camera.axes);
    CHECK(t.sequence.name == "fly-in");
    CHECK(t.sequence.frame_count == 6);
    CHECK(t.sequence.fps == 3.0);
    CHECK(t.tone == frame.tones.tone);
    CHECK(t.depth == frame.tones.depth);
    CHECK(t.face == frame.tones.face);
  }
  std::string why;
  auto in = codec::image_codec().open((dir / "tape/frame_0002.exr").string(), why);
  REQUIRE(in);
  CHECK(in->format(2) == codec::Sample::uint32);
  CHECK(in->number("aeoss:time") == Approx(1.0 / 3.0));
  CHECK(in->number("aeoss:lat") == Approx(30.4663).margin(1e-3));
}

TEST_CASE("Frame 4 from the tape gives the same bytes as rendering from scratch", "[app][tape]") {
  RenderOptions o = render_options("tape-src");
  o.tape = true;
  const auto taped = run_render(o).directory;

  struct Case {
    std::optional<std::string> preset;
    std::vector<std::string> sets;
    std::string frames;
  };
  const std::vector<Case> cases = {
      {"visual", {}, "all"},
      {std::nullopt, {"noise=30", "polarity=black-hot", "bits=5"}, "all"},
      {"llltv", {"kernel.gaussian=[40, 30]", "column_sensitivity=[100, 80]"}, "all"},
      {std::nullopt,
       {"auto_gain=true", "auto_gain_window=3"},
       "4-6"},  // windows reach frames not re-run
  };
  int n = 0;
  std::filesystem::path visual;
  for (const Case& c : cases) {
    ++n;
    SensorOptions s;
    s.tape = taped;
    s.out = test::scratch_dir("tape-sensor-" + std::to_string(n));
    s.quiet = true;
    s.preset = c.preset;
    s.sets = c.sets;
    s.frames = c.frames;
    const SensorSummary from_tape = run_sensor(s);
    RenderOptions r = render_options("tape-scratch-" + std::to_string(n));
    r.preset = c.preset;
    r.sets = c.sets;
    r.frames = c.frames;
    const RenderSummary scratch = run_render(r);
    INFO("case " << n);
    CHECK(from_tape.rendered == scratch.rendered);
    same_frames(from_tape.directory, scratch.directory, scratch.rendered);
    if (n == 1) {
      CHECK(from_tape.directory.filename() == "fly-in-visual");
      visual = from_tape.directory;
    }
  }
  // The settings really changed the frames.
  CHECK(bytes(taped / "frame_0003.png") != bytes(visual / "frame_0003.png"));
  SensorOptions bad;
  bad.tape = taped;
  bad.out = test::scratch_dir("tape-bad");
  bad.preset = "radar";
  CHECK_THROWS_AS(run_sensor(bad), UsageError);
}

TEST_CASE("every format is deterministic, decodes, and embeds the frame's record",
          "[app][output]") {
  std::filesystem::path png_dir;
  for (const std::string format : {"png", "png16", "tiff", "exr"}) {
    RenderOptions a = render_options("fmt-a-" + format), b = render_options("fmt-b-" + format);
    a.format = b.format = format;
    a.threads = 1;
    b.threads = 2;
    b.frames = "2-6x2";
    const auto da = run_render(a).directory;
    // A second apart, so that a wall-clock stamp in the file would differ.
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    const auto db = run_render(b).directory;
    const std::string ext = std::string(extension(*parse_image_format(format)));
    same_frames(da, db, {2, 4, 6}, ext);
    const auto file = da / ("frame_0003" + ext);
    const auto record = nlohmann::json::parse(read_description(file));
    CHECK(record["frame"] == 3);
    CHECK(record["sensor"]["preset"] == "flir");
    CHECK(record["camera"]["resolution"] == nlohmann::json({160, 120}));
    const Image<float> grey = read_grey(file);
    CHECK(grey.width == 160);
    if (format == "png") png_dir = da;
    const Image<float> png = read_grey(png_dir / "frame_0003.png");
    if (format != "png") {
      // The same levels at any bit depth: 16-bit and float frames round to the 8-bit ones.
      double worst = 0.0;
      for (std::size_t i = 0; i < grey.size(); ++i)
        worst = std::max(worst, std::abs(double(grey.pixels[i]) - png.pixels[i]));
      CHECK(worst <= 0.51);
    }
  }
  RenderOptions bad = render_options("fmt-bad");
  bad.format = "jpeg";
  CHECK_THROWS_AS(run_render(bad), UsageError);
}

TEST_CASE("resume renders only what is missing or invalid, and gives the same bytes",
          "[app][resume]") {
  const auto whole = run_render(render_options("resume-whole")).directory;
  RenderOptions o = render_options("resume");
  const auto dir = run_render(o).directory;
  // What a killed run leaves: a frame cut short, one never written, one from other
  // settings, and a stray temporary file.
  std::filesystem::resize_file(dir / "frame_0003.png", 100);
  std::filesystem::remove(dir / "frame_0005.png");
  {
    RenderOptions other = o;
    other.sets = {"noise=50"};
    other.frames = "6";
    run_render(other);
  }
  std::ofstream(dir / ".frame_0002.999-0.tmp.png") << "partial";
  o.resume = true;
  const RenderSummary resumed = run_render(o);
  CHECK(resumed.rendered == std::vector<int>{3, 5, 6});
  same_frames(whole, dir, {1, 2, 3, 4, 5, 6});
  std::ifstream in(dir / "manifest.json");
  const auto m = nlohmann::json::parse(in);
  REQUIRE(m["frames"].size() == 6);
  CHECK(m["frames"][3]["frame"] == 4);
  // A second resume finds nothing to do.
  CHECK(run_render(o).rendered.empty());
}

TEST_CASE("a frame that cannot be written stops the run with an output error and no partial frame",
          "[app][errors]") {
  RenderOptions o = render_options("unwritable");
  std::filesystem::create_directories(o.out / "fly-in" /
                                      "frame_0004.png");  // a folder where a frame goes
  try {
    run_render(o);
    FAIL("no error");
  } catch (const OutputError& e) {
    CHECK(std::string(e.what()).find("frame_0004.png: cannot write") != std::string::npos);
  }
  for (const auto& e : std::filesystem::directory_iterator(o.out / "fly-in"))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  CHECK_FALSE(std::filesystem::exists(o.out / "fly-in" / "manifest.json"));
}

TEST_CASE("compare: identical, and known differences", "[app][compare]") {
  const auto dir = test::scratch_dir("compare");
  DisplayImage a{Image<std::uint16_t>(32, 32, 100), 8}, b = a;
  for (int i = 0; i < 32; ++i) b.levels.at(i, 5) = 110;  // one line of 32 off by 10
  write_frame(dir / "a.png", a, ImageFormat::png8);
  write_frame(dir / "b.png", b, ImageFormat::png8);
  CompareOptions o{dir / "a.png", dir / "a.png", 8.0, true};
  const CompareSummary same = run_compare(o);
  CHECK(same.overall.rmse == 0.0);
  CHECK(std::isinf(same.overall.psnr));
  CHECK(same.overall.ssim == Approx(1.0));
  o.b = dir / "b.png";
  const CompareSummary d = run_compare(o);
  CHECK(d.overall.rmse == Approx(std::sqrt(100.0 / 32.0)));
  CHECK(d.overall.psnr == Approx(10.0 * std::log10(255.0 * 255.0 * 32.0 / 100.0)));
  CHECK(d.overall.max_difference == Approx(10.0));
  CHECK(d.overall.share_over_threshold == Approx(1.0 / 32.0));
  CHECK(d.overall.ssim < 1.0);
  CHECK(d.overall.ssim > 0.5);
  o.b = dir / "missing.png";
  CHECK_THROWS_AS(run_compare(o), InputError);
}

TEST_CASE("video: an MP4 ffmpeg can read, and a clear error without ffmpeg", "[app][video]") {
  const auto dir = run_render(render_options("video")).directory;
  VideoOptions v;
  v.sequence = dir;
  v.quiet = true;
  v.ffmpeg = "/nonexistent/ffmpeg";
  try {
    run_video(v);
    FAIL("no error");
  } catch (const OutputError& e) {
    CHECK(std::string(e.what()).find("ffmpeg not found") != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(dir / "fly-in.mp4"));
  if (find_program("ffmpeg").empty()) return;  // the rest needs ffmpeg installed
  v.ffmpeg = "ffmpeg";
  v.ffv1 = true;
  const auto files = run_video(v);
  REQUIRE(files.size() == 2);
  for (const auto& f : files) {
    REQUIRE(std::filesystem::exists(f));
    CHECK(std::filesystem::file_size(f) > 1000);
  }
  // ffmpeg decodes all six frames back.
  const std::string probe = "ffmpeg -v error -i " + files[0].string() +
                            " -f null - 2>&1 && ffmpeg -v error -i " + files[1].string() +
                            " -map 0:v -f framemd5 - 2>/dev/null | grep -c '^0,'";
  FILE* p = popen(probe.c_str(), "r");
  REQUIRE(p);
  char buf[64] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  REQUIRE(got);
  CHECK(std::atoi(buf) == 6);
}

TEST_CASE("automatic gain is the same for any split of the frame range",
          "[app][determinism][auto_gain]") {
  RenderOptions whole = render_options("auto-whole"), part = render_options("auto-part");
  whole.sets = part.sets = {"auto_gain=true", "auto_gain_window=4"};
  whole.threads = 2;
  part.threads = 1;
  part.frames = "5,2";
  const auto a = run_render(whole).directory, b = run_render(part).directory;
  same_frames(a, b, {2, 5});
  // The gain follows the scene: the frames differ from fixed-gain ones.
  const auto fixed = run_render(render_options("auto-fixed")).directory;
  CHECK(bytes(a / "frame_0005.png") != bytes(fixed / "frame_0005.png"));
  std::ifstream in(a / "manifest.json");
  CHECK(nlohmann::json::parse(in)["frames"][4]["sensor"]["auto_gain"]["window"] == 4);
}

TEST_CASE("the streamed manifest has exactly the bytes nlohmann's dump(2) gives",
          "[app][manifest]") {
  // Records with every kind of value the writer handles itself: floats of every
  // magnitude (fixed and exponent forms, subnormals, -0, NaN and infinity as null),
  // integers at their limits, nested and empty objects and arrays, strings with every
  // escape and with UTF-8 (which nlohmann itself escapes).
  std::vector<double> floats = {0.0,
                                -0.0,
                                1.0,
                                -1.5,
                                0.1,
                                1.0 / 3.0,
                                1e-4,
                                1e-5,
                                123456789012345.0,
                                1e15,
                                1e16,
                                1e17,
                                1e21,
                                1e-300,
                                5e-324,
                                2.2250738585072014e-308,
                                1.7976931348623157e308,
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                30.4700,
                                -86.53,
                                639.5};
  std::uint64_t bits = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 2000; ++i) {  // random bit patterns: every exponent
    bits = bits * 6364136223846793005ull + 1442695040888963407ull;
    double d;
    std::memcpy(&d, &bits, sizeof d);
    floats.push_back(d);
    floats.push_back(static_cast<double>(static_cast<float>(i) * 0.37f));
  }
  std::string every_byte;
  for (int c = 1; c < 128; ++c) every_byte += static_cast<char>(c);
  std::map<int, nlohmann::json> fresh;
  for (int f = 1; f <= 40; ++f) {
    nlohmann::json record = {
        {"file", "frame_" + std::to_string(f) + ".png"},
        {"frame", f},
        {"floats", nlohmann::json::array()},
        {"ints",
         {std::numeric_limits<std::int64_t>::min(), -1, 0,
          std::numeric_limits<std::int64_t>::max()}},
        {"unsigned", std::numeric_limits<std::uint64_t>::max()},
        {"flags", {true, false, nullptr}},
        {"empty", {{"object", nlohmann::json::object()}, {"array", nlohmann::json::array()}}},
        {"nested",
         {{"a", {{"b", {1, {{"c", "d"}}, nlohmann::json::array({nlohmann::json::array()})}}}}}},
        {"text", every_byte},
        {"utf8", "h\xC3\xB6he \xE2\x80\x94 \xF0\x9F\x9B\xA9 \x7F"},
        {"quote\"key\\\n", "value\t"},
    };
    for (std::size_t i = static_cast<std::size_t>(f - 1) * 100;
         i < floats.size() && i < static_cast<std::size_t>(f) * 100; ++i)
      record["floats"].push_back(floats[i]);
    if (f <= 23) record["floats"].push_back(floats[static_cast<std::size_t>(f - 1)]);
    fresh.emplace(f, std::move(record));
  }
  const nlohmann::json header = {
      {"sequence", "bytes"}, {"scene", "a \"b\" c"}, {"zeta", {1.5, "x"}}};
  const auto dir = test::scratch_dir("manifest-bytes");
  write_manifest(dir, header, 40, ImageFormat::png8, fresh);

  nlohmann::json whole = header;
  whole["frame_count"] = 40;
  whole["format"] = to_string(ImageFormat::png8);
  whole["pattern"] = frame_file_pattern(40, ImageFormat::png8);
  whole["frames"] = nlohmann::json::array();
  for (const auto& [f, record] : fresh) whole["frames"].push_back(record);
  whole["frames_present"] = 40;
  const std::string expected = whole.dump(2) + "\n";
  const std::string got = bytes(dir / "manifest.json");
  REQUIRE(got.size() == expected.size());
  CHECK(got == expected);

  // No frames at all: "frames": [] and a count of 0.
  const auto empty = test::scratch_dir("manifest-bytes-empty");
  write_manifest(empty, header, 5, ImageFormat::png16, {});
  nlohmann::json none = header;
  none["frame_count"] = 5;
  none["format"] = to_string(ImageFormat::png16);
  none["pattern"] = frame_file_pattern(5, ImageFormat::png16);
  none["frames"] = nlohmann::json::array();
  none["frames_present"] = 0;
  CHECK(bytes(empty / "manifest.json") == none.dump(2) + "\n");
}
