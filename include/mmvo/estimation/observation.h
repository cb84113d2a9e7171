// The observation model the estimators share (CME, map tracking, the window bundle adjustment,
// landmark association): how well a keypoint is located, and the depth term.
#pragma once

#include <cmath>

namespace mmvo {

// A keypoint detected at pyramid level `octave` is quantised to that level's pixels: its location
// is known to scale_factor^octave px, and its residuals are divided by that.
inline double OctaveSigmaPx(double scale_factor, int octave) { return std::pow(scale_factor, octave); }

// A depth measurement as a virtual stereo disparity (ORB-SLAM2's RGB-D term): bf (1/z_meas - 1/z),
// with bf [px m] the focal length times a virtual baseline, `inv_z_meas` the inverse measured depth
// [1/m] and z the estimated depth [m]. Its derivative by z is bf / z². `bf` may carry a further
// scale (1 / sigma). A template so that automatic differentiation can evaluate it too.
template <class T>
T DisparityResidual(double bf, double inv_z_meas, const T& z) {
  return T(bf) * (T(inv_z_meas) - T(1.0) / z);
}

}  // namespace mmvo
