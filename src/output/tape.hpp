#pragma once
/// The tape: each frame as it leaves Frame 3, before Frame 4 (the seed's Video
/// Assembler output stored "on tape" so that Frame 4 can re-run a sequence without
/// recomputing its geometry). One OpenEXR file per frame, `tape/frame_0001.exr`, with
/// channels `Y` (tone, float, 0–255 scale), `Z` (distance from the sensor, float
/// metres, infinity where nothing is hit) and `id` (face index, uint32; 4294967295
/// where no face is seen), losslessly compressed (ZIP), and header attributes:
///
///  - `aeoss:frame` (JSON): the exact frame specification — frame, time, camera
///    (position, axes, field-of-view tangents, resolution), attitude, geodetic
///    position, conditions, the sensor settings in force, seed;
///  - `aeoss:sequence` (JSON): sequence name, frame count, fps;
///  - readable copies as plain attributes: `aeoss:time`, `aeoss:lat`, `aeoss:lon`,
///    `aeoss:height`, `aeoss:heading`, `aeoss:pitch`, `aeoss:roll`, `aeoss:day_night`,
///    `aeoss:fog_half_distance`.
///
/// Tones are stored as the float they are, so Frame 4 from the tape gives the same
/// bytes as Frame 4 straight after Frame 3.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

struct TapeSequence {
  std::string name;
  int frame_count = 0;
  double fps = 30.0;
};

struct TapeFrame {
  FrameSpec spec;
  TapeSequence sequence;
  ToneImage tone;
  DepthImage depth;
  FaceIdImage face;
};

/// `frame_0001.exr` (same numbering as the display frames).
std::string tape_file_name(int frame, int frame_count);

void write_tape_frame(const std::filesystem::path& file, const TapeFrame& frame);
/// Reads a tape frame; `images` false reads the header only. Throws `InputError`.
TapeFrame read_tape_frame(const std::filesystem::path& file, bool images = true);

}  // namespace aeoss
