// Intensity-centroid orientation (Rublee et al., ORB, ICCV 2011), shared by every point detector:
// the angle of the vector from the keypoint to the centroid m = (m10, m01) / m00 of the circular
// patch around it, measured at the keypoint's pyramid level so that the orientation refers to the
// same pixels rBRIEF is steered on. Internal to libmmvo.
#pragma once

#include <vector>

#include "mmvo/features/frame_images.h"

namespace mmvo::internal {

// Sets angle [deg, in [0, 360)] of every keypoint whose angle is < 0, from the disc of `radius_px`
// level pixels around it in images.Level(octave) (pixels outside the level are left out). Keypoints
// that already carry an orientation are left alone. Octaves must lie in the pyramid.
void AssignIntensityCentroidAngles(const FrameImages& images, int radius_px, std::vector<cv::KeyPoint>* keypoints);

}  // namespace mmvo::internal
