// cv::ORB configured from OrbOptions for one pyramid level: the rBRIEF descriptor runs it on each
// level of the shared FrameImages pyramid (frame_images.h) instead of letting cv::ORB build its
// own. Internal to libmmvo.
#pragma once

#include <opencv2/features2d.hpp>

#include "mmvo/features/orb_options.h"

namespace mmvo::internal {

inline cv::Ptr<cv::ORB> MakeSingleLevelCvOrb(const OrbOptions& o) {
  // WTA_K = 2 gives the 256-bit, 32-byte rBRIEF of the ORB paper; one level with first level 0,
  // so that cv::ORB treats the image it is given as the keypoints' own level.
  constexpr int kWtaK = 2;
  constexpr int kFirstLevel = 0;
  constexpr int kLevels = 1;
  return cv::ORB::create(o.max_features, static_cast<float>(o.scale_factor), kLevels, o.edge_threshold, kFirstLevel,
                         kWtaK, o.score_type == "fast" ? cv::ORB::FAST_SCORE : cv::ORB::HARRIS_SCORE, o.patch_size,
                         o.fast_threshold);
}

}  // namespace mmvo::internal
