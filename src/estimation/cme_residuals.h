// Internal to CME: prepared correspondences and the residual blocks with their analytic Jacobians
// with respect to the left perturbation xi = (rho, phi) described in mmvo/estimation/cme.h.
#pragma once

#include <Eigen/Core>

#include "mmvo/core/camera.h"
#include "mmvo/core/pose.h"
#include "mmvo/estimation/cme.h"

namespace mmvo {
namespace cme_internal {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat26 = Eigen::Matrix<double, 2, 6>;

// A keyframe point and its observation in the normalised image plane of the current camera.
struct PreparedPoint {
  Vec3 X = Vec3::Zero();  // keyframe frame [m]
  Vec2 m = Vec2::Zero();  // undistorted, normalised
};

// A keyframe segment and the current segment's supporting line in the normalised plane,
// l = (a, b, c) with a² + b² = 1, so l·(x, y, 1) is a signed distance.
struct PreparedLine {
  Vec3 P = Vec3::Zero(), Q = Vec3::Zero();  // keyframe frame [m]
  Vec3 l = Vec3::Zero();
  double half_length = 0.0;  // half the current segment's length, normalised units
};

// One residual block: `dim` rows of r and J are meaningful (1 or 2); `valid` is false when a
// projected point is behind the camera or the projected segment has collapsed.
struct Block {
  int dim = 2;
  bool valid = false;
  bool robust = true;  // false: plain least squares (the rotation prior: no outlier to reject)
  Vec2 r = Vec2::Zero();
  Mat26 J = Mat26::Zero();
};

PreparedPoint PreparePoint(const PinholeCamera& camera, const Vec3& X, const Vec2& px);
// Returns false when the current segment is too short to define a line.
bool PrepareLine(const PinholeCamera& camera, const LineCorrespondence& c, PreparedLine* out);

// T <- Delta(xi) * T.
Isometry3 Retract(const Vec6& xi, const Isometry3& T);

// `focal_px` scales normalised residuals to pixels. J is filled when `with_jacobian`.
Block PointBlock(const PreparedPoint& p, const Isometry3& T, double focal_px, bool with_jacobian);
// The current frame's depth z_meas of a point, as a virtual stereo disparity (ORB-SLAM2's RGB-D
// residual): r = bf (1/z_meas - 1/z) with z the transformed point's depth and bf [px m] the
// virtual baseline times the focal length. One row.
Block DepthBlock(const PreparedPoint& p, double z_meas_m, const Isometry3& T, double bf_px_m, bool with_jacobian);
Block LineDistanceBlock(const PreparedLine& l, const Isometry3& T, double focal_px, bool with_jacobian);
Block LineOrientationBlock(const PreparedLine& l, const Isometry3& T, double focal_px, bool with_jacobian);

}  // namespace cme_internal
}  // namespace mmvo
