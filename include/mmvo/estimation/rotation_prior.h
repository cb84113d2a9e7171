// A prior on a rotation — the gyro's, integrated between two frames — as the estimators take it:
// CME (on the frame's rotation), tracking against the map, and the window bundle adjustment
// (between two keyframes).
#pragma once

#include "mmvo/core/pose.h"

namespace mmvo {

// The residual of a rotation R under the prior is L Log(R R_target_source^T) (left perturbation,
// target frame), with LᵀL the inverse of the prior's covariance [rad²]: three rows in units of
// one standard deviation, plain least squares. The robust loss would reject the prior exactly
// where the visual terms are wrong together (blur, rotation / translation ambiguity), which is
// where it matters.
struct RotationPrior {
  bool enabled = false;
  Mat3 R_target_source = Mat3::Identity();
  Mat3 sqrt_information = Mat3::Zero();  // L [1/rad]

  // The same prior on R_target_source * R_source_other: the rotation composed on the right.
  RotationPrior ComposedRight(const Mat3& R_source_other) const {
    RotationPrior p = *this;
    p.R_target_source = R_target_source * R_source_other;
    return p;
  }
};

// The prior of a measured rotation with covariance `covariance_rad2`, its standard deviation
// raised to at least `min_sigma_rad` in every direction (the gyro's bias and the model's own
// error are not in the covariance). False when the covariance is not positive definite.
bool MakeRotationPrior(const Mat3& R_target_source, const Mat3& covariance_rad2, double min_sigma_rad,
                       RotationPrior* prior);

}  // namespace mmvo
