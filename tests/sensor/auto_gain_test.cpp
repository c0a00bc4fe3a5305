#include "sensor/auto_gain.hpp"

#include <catch2/catch.hpp>

#include "sensor/sensor.hpp"

using namespace aeoss;

namespace {
/// An image whose tones are spread evenly over [low, high).
ToneImage spread(float low, float high, int n = 10000) {
  ToneImage image(n, 1);
  for (int i = 0; i < n; ++i)
    image.at(i, 0) = low + (high - low) * (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
  return image;
}
}  // namespace

TEST_CASE("tone percentiles of a known spread", "[sensor][auto_gain]") {
  const ToneHistogram h = tone_histogram(spread(50.0f, 150.0f));
  CHECK(tone_percentile(h, 0.0) == Approx(50.0).margin(0.25));
  CHECK(tone_percentile(h, 50.0) == Approx(100.0).margin(0.25));
  CHECK(tone_percentile(h, 98.0) == Approx(148.0).margin(0.25));
  double gain = 0, brightness = 0;
  gain_for_range({50.0, 150.0}, gain, brightness);
  CHECK(gain == Approx(2.55));
  CHECK(gain * 50.0 + brightness == Approx(0.0).margin(1e-9));
  CHECK(gain * 150.0 + brightness == Approx(255.0));
  gain_for_range({100.0, 100.0}, gain, brightness);  // a flat scene: at most 255 per tone
  CHECK(gain == Approx(255.0));
}

TEST_CASE("automatic gain puts the scene's range onto black and white", "[sensor][auto_gain]") {
  const ToneImage tones = spread(80.0f, 120.0f);
  SensorSettings s;
  REQUIRE(sensor_preset("visual", s));
  s.auto_gain = {true, 1, 0.0, 100.0};
  const DisplayImage d = run_frame4(tones, s, {{0.375, 0.375}, 1, 1, std::nullopt});
  CHECK(d.levels.pixels.front() == 0);
  CHECK(d.levels.pixels.back() >= 253);
  CHECK(d.levels.pixels[5000] == Approx(127.5).margin(1.5));
}

TEST_CASE("the smoothed gain moves linearly over its window and does not pump",
          "[sensor][auto_gain]") {
  // Frames 1-10 dim, 11-20 bright: a window of 5 ramps the range over five frames.
  std::vector<ToneHistogram> frames;
  for (int f = 1; f <= 20; ++f)
    frames.push_back(tone_histogram(f <= 10 ? spread(40, 80) : spread(140, 180)));
  auto range_at = [&](int frame, int window) {
    std::vector<const ToneHistogram*> w;
    for (int f = window_start(frame, window); f <= frame; ++f)
      w.push_back(&frames[static_cast<std::size_t>(f - 1)]);
    return window_range(w, 0.0, 100.0);
  };
  CHECK(window_start(3, 5) == 1);
  CHECK(range_at(10, 5).low == Approx(40.0).margin(0.3));
  for (int k = 1; k <= 5; ++k)
    CHECK(range_at(10 + k, 5).low == Approx(40.0 + 100.0 * k / 5).margin(0.3));
  CHECK(range_at(20, 5).low == Approx(140.0).margin(0.3));

  // A small hot object (1 % of the view) entering and leaving moves the 2–98 % range by
  // under a tone, where a min/max range would jump by the object's whole tone.
  ToneImage base = spread(60, 100), hot = base;
  for (int i = 0; i < 100; ++i) hot.pixels[static_cast<std::size_t>(i * 100)] = 250.0f;
  const ToneHistogram hb = tone_histogram(base), hh = tone_histogram(hot);
  CHECK(std::abs(tone_percentile(hh, 98.0) - tone_percentile(hb, 98.0)) < 1.0);
  CHECK(tone_percentile(hh, 100.0) - tone_percentile(hb, 100.0) > 100.0);
}
