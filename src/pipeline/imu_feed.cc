#include "mmvo/pipeline/imu_feed.h"

namespace mmvo {

void ImuFeed::Until(double t_cam, FrameProcessor& processor) {
  const double t_imu = t_cam + processor.ImuTimeOffsetS();
  while (next_ < samples_.size()) {
    processor.AddImu(samples_[next_]);
    if (samples_[next_++].timestamp_s >= t_imu) break;
  }
}

}  // namespace mmvo
