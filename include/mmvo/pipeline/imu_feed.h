// Feeding a recording's IMU samples to a frame processor along with its frames.
#pragma once

#include <cstddef>

#include "mmvo/core/frame.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

// Hands a sequence's IMU samples to a processor in time order: before the frame at t_cam, every
// sample up to the first one at or after t_cam + its IMU time offset (tracker.imu.time_offset_s).
class ImuFeed {
 public:
  explicit ImuFeed(const ImuSamples& samples) : samples_(samples) {}
  void Until(double t_cam, FrameProcessor& processor);

 private:
  const ImuSamples& samples_;
  size_t next_ = 0;
};

}  // namespace mmvo
