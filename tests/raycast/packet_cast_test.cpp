#include "raycast/packet_cast.hpp"

#include <catch2/catch.hpp>
#include <cstdio>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "raycast/raycast.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

TEST_CASE("plain packets agree with the cross-check's caster on the fly-in", "[raycast]") {
  const FlightPath path =
      read_flight_path(test::source_dir() / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster reference(env);
  const PacketCaster plain(env);
  FaceIdImage face;
  DepthImage depth;
  for (const int frame : {1, path.frame_count / 2, path.frame_count}) {
    Camera camera = frame_spec(path, env, frame).camera;
    // The shipped size, and one that is no multiple of the 4×4 packets.
    for (const auto& [w, h] : {std::pair{camera.width, camera.height}, std::pair{322, 243}}) {
      camera.tan_half_v *= static_cast<double>(h) / camera.height * camera.width / w;
      camera.width = w;
      camera.height = h;
      const Visibility seen = reference.cast(camera);
      plain.cast(camera, face, depth);
      REQUIRE(face.width == w);
      REQUIRE(face.height == h);
      std::size_t same = 0, sky_agree = 0;
      for (std::size_t i = 0; i < face.size(); ++i) {
        if (face.pixels[i] != seen.face.pixels[i]) continue;
        ++same;
        if (face.pixels[i] == no_face) {
          ++sky_agree;
          CHECK(std::isinf(depth.pixels[i]));
        } else {
          // The same face along the same ray: the same distance, to float rounding.
          REQUIRE(depth.pixels[i] == Approx(seen.depth.pixels[i]).epsilon(1e-4));
        }
      }
      const double agreement = static_cast<double>(same) / static_cast<double>(face.size());
      std::printf("plain packets, frame %d at %dx%d: agreement %.6f (%zu of %zu sky)\n", frame, w,
                  h, agreement, sky_agree, same);
      CHECK(agreement >= 0.999);
    }
  }
}
