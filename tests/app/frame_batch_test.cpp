// FrameBatch (app/batch.hpp): file names and records, --resume, redo, stale
// temporaries, the manifest of complete frames, and stopping on a signal.
#include <signal.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "app/batch.hpp"
#include "app/pipeline.hpp"
#include "flight/flight_path.hpp"
#include "output/output.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

struct Tiny {
  FlightPath path = read_flight_path(test::source_dir() / "tests/cases/tiny/fly-in.toml");
  Environment env = compile_scene(path.scene);
  std::vector<FrameSpec> specs = frame_specs(path, env, {1, 2, 3, 4});
};

std::vector<int> frames_of(const FrameBatch& batch) {
  std::vector<int> frames;
  for (std::size_t i : batch.todo()) frames.push_back(batch.specs()[i].frame);
  return frames;
}

/// Renders every frame to do into the batch's folder.
void render_all(FrameBatch& batch, const Environment& env) {
  batch.run([&](std::size_t i, const FrameSpec& spec, nlohmann::json& record) {
    write_frame(batch.directory() / batch.file(i), render_frame(env, spec).display,
                ImageFormat::png8, frame_description(record));
    record["timings_ms"] = {{"sensor", 0.0}};
  });
}

}  // namespace

TEST_CASE("FrameBatch: resume skips valid frames, redo puts skipped ones back", "[app][batch]") {
  const Tiny t;
  const auto dir = test::scratch_dir("frame-batch") / "tiny";
  auto settings = [&](bool resume) {
    return BatchSettings{dir, t.path.frame_count, ImageFormat::png8, 2, resume, true, {}};
  };
  {
    FrameBatch batch(settings(false), t.specs);
    CHECK(batch.file(2) == frame_file_name(3, t.path.frame_count));
    batch.skip_done();
    CHECK(frames_of(batch) == std::vector<int>{1, 2, 3, 4});
    batch.create_folders();
    render_all(batch, t.env);
    CHECK(batch.completed() == std::vector<int>{1, 2, 3, 4});
    batch.write_manifest({{"sequence", "tiny"}});
    CHECK_NOTHROW(batch.end());
  }
  std::filesystem::remove(dir / frame_file_name(2, t.path.frame_count));
  std::filesystem::resize_file(dir / frame_file_name(4, t.path.frame_count), 50);
  const auto stale = dir / ".frame_0001.4194304-0.tmp.png";
  std::ofstream(stale) << "partial";
  {
    FrameBatch batch(settings(false), t.specs);
    batch.skip_done();  // without --resume: every frame
    CHECK(frames_of(batch) == std::vector<int>{1, 2, 3, 4});
  }
  {
    FrameBatch batch(settings(true), t.specs);
    batch.skip_done([](const FrameSpec& spec) { return spec.frame != 3; });
    CHECK(frames_of(batch) == std::vector<int>{2, 3, 4});
    batch.redo([](const FrameSpec& spec) { return spec.frame == 1; });
    CHECK(frames_of(batch) == std::vector<int>{1, 2, 3, 4});
  }
  FrameBatch batch(settings(true), t.specs);
  batch.skip_done();
  CHECK(frames_of(batch) == std::vector<int>{2, 4});
  batch.create_folders();
  CHECK(!std::filesystem::exists(stale));
  render_all(batch, t.env);
  CHECK(batch.completed() == std::vector<int>{2, 4});
  batch.write_manifest({{"sequence", "tiny"}});
  std::ifstream in(dir / "manifest.json", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto m = nlohmann::json::parse(bytes);
  // Records kept as text until the manifest is written stand in it as dump(2) puts them.
  CHECK(bytes == m.dump(2) + "\n");
  REQUIRE(m["frames"].size() == 4);
  CHECK(m["frames_present"] == 4);
  // The per-run fields only in the records of frames this run wrote.
  CHECK(!m["frames"][0].contains("timings_ms"));
  CHECK(m["frames"][1].contains("timings_ms"));
}

TEST_CASE("FrameBatch: after a signal no frame starts, and end() throws Interrupted",
          "[app][batch]") {
  const Tiny t;
  const auto dir = test::scratch_dir("frame-batch-signal") / "tiny";
  FrameBatch batch({dir, t.path.frame_count, ImageFormat::png8, 1, false, true, {}}, t.specs);
  batch.create_folders();
  std::atomic<int> started{0};
  batch.run([&](std::size_t, const FrameSpec&, nlohmann::json&) {
    if (started++ == 0) raise(SIGTERM);  // recorded by the batch's watch, not fatal
  });
  CHECK(started == 1);
  CHECK(batch.completed().size() == 1);
  try {
    batch.end();
    FAIL("end() did not throw");
  } catch (const Interrupted& e) {
    CHECK(e.exit_code() == 143);
    CHECK(std::string(e.what()) == "interrupted after 1 of 4 frames");
  }
}
