// Options of a synthetic RGB-D(-IMU) sequence (YAML: top-level key `synthetic`).
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/synth/imu_sim.h"
#include "mmvo/synth/renderer.h"
#include "mmvo/synth/sensor_model.h"
#include "mmvo/synth/trajectory.h"

namespace mmvo {

// Colour motion blur: the mean of `samples` renders spread over the exposure, centred on the frame
// stamp (so the ground-truth pose is the mean pose). Depth is not blurred.
struct MotionBlurOptions {
  bool enabled = false;
  double exposure_s = 0.015;  // exposure time [s]
  int samples = 5;            // sub-frame renders per frame

  void Visit(OptionVisitor& v);
};

// Sudden brightness changes, as auto-exposure produces: listed frames and, optionally, a periodic
// pattern are rendered with colour times `gain`.
struct ExposureJumpOptions {
  std::vector<std::string> frames;  // frame indices or ranges "a-b" (inclusive)
  int period_frames = 0;            // jumps start at frames k * period_frames, k >= 1 (0 = none)
  int duration_frames = 3;          // frames per periodic jump
  double gain = 1.8;                // brightness factor during a jump

  void Visit(OptionVisitor& v);
};

struct SyntheticOptions {
  int frames = 300;              // number of frames
  double fps = 30.0;             // frame rate [Hz]
  double start_time_s = 1000.0;  // timestamp of frame 0 [s]
  int seed = 1;                  // scene textures, sensor and IMU noise
  double depth_scale = 5000.0;   // raw depth units per metre of the produced depth images
  // Rolling shutter: rows are rendered top to bottom from the trajectory's pose at their own
  // time, the last readout_ms after the first, the frame's timestamp at the middle row (the
  // camera's CameraOptions::readout_ms / timestamp_row). Depth shares the colour image's row times.
  double readout_ms = 0.0;
  TrajectoryOptions trajectory;
  RenderOptions render;
  SensorOptions sensor;
  MotionBlurOptions motion_blur;
  ExposureJumpOptions exposure_jumps;
  std::vector<std::string> black_frames;  // frames (indices or "a-b") whose colour is all zero
  bool black_frames_zero_depth = false;   // black frames lose their depth too
  ImuSimOptions imu;

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (synthetic.<key>)

  // Timestamp of frame i: start_time_s + i / fps, rounded to microseconds (what text files keep).
  double FrameTimestamp(int index) const;
};

// Parses frame lists such as {"50-52", "120"} into sorted, unique indices. Throws ConfigError
// naming `key` and the bad item for anything that is not a non-negative integer or an increasing
// range a-b.
std::vector<int> ParseFrameList(const std::vector<std::string>& items, const std::string& key);

}  // namespace mmvo
