// Internal: whether a run's depth images hold anything the tracker can use. A depth image that is
// all zero (no measurement; a 32FC1 image of NaN converts to 0), all saturated, or whose values in
// metres are all absurd (a wrong depth_scale) gives no 3-D point: every frame is then lost, and
// the run should say why instead of reporting only "lost".
#pragma once

#include <string>

#include "mmvo/core/frame.h"

namespace mmvo {

class DepthCheck {
 public:
  static constexpr double kMinDepth_m = 0.1;
  static constexpr double kMaxDepth_m = 30.0;
  static constexpr double kMinValidFraction = 0.005;  // of the sampled pixels, for a frame to count

  // Samples every 4th pixel of every 4th row (cheap next to tracking: ~20 thousand pixels).
  void Add(const RgbdFrame& frame);
  int frames() const { return frames_; }              // frames with a depth image
  int valid_frames() const { return valid_frames_; }  // ... of which any usable
  // "" when a frame had usable depth or none was seen; otherwise the reason, for a message.
  std::string Problem() const;
  int seen() const { return seen_; }  // frames, with or without depth

 private:
  int seen_ = 0, frames_ = 0, valid_frames_ = 0;
  long zero_ = 0, saturated_ = 0, near_ = 0, far_ = 0, valid_ = 0;
  double depth_scale_ = 0.0;
};

}  // namespace mmvo
