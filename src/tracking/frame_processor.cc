#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

const char* ToString(TrackingState state) {
  switch (state) {
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kPredicted:
      return "predicted";
    case TrackingState::kLost:
      return "lost";
  }
  return "unknown";
}

}  // namespace mmvo
