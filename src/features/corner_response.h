// The Shi–Tomasi corner response of the GFTT detector (SPEC §3, Eq. 4.1): the smaller eigenvalue
// of the gradient second-moment matrix, for the 3 x 3 Sobel gradient and a 3 x 3 window, the
// configuration of `features.gftt` (block_size 3). Internal to libmmvo.
#pragma once

#include <opencv2/core.hpp>

namespace mmvo::internal {

// response = min eigenvalue at every pixel of `gray` (CV_8UC1, non-empty), CV_32F of its size, with
// the scaling and borders of cv::cornerMinEigenVal(gray, response, 3, 3): the derivatives carry the
// factor 1 / (4 * 3 * 255) and both the image and the moment sums are extended by reflect-101.
// The gradients, their products and the window sums are exact integers here and are scaled once,
// where OpenCV scales the derivatives and sums in float, so the two agree to float rounding
// (relative 1e-6 of the frame's best response), in about a fifth of the time: one pass over the rows
// with a three-row ring, SIMD through OpenCV's universal intrinsics for the eigenvalue. Images
// smaller than 3 x 3 go to cv::cornerMinEigenVal. A region of a larger image is treated as an image
// of its own (its borders reflected), where OpenCV's filters would read the pixels around it.
void MinEigenResponse3x3(const cv::Mat& gray, cv::Mat* response);

}  // namespace mmvo::internal
