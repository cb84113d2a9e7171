// Pose conventions used throughout MMVO.
//
// Transforms are named T_<target>_<source>: T_world_cam maps a point from camera coordinates into
// world coordinates (p_world = T_world_cam * p_cam), i.e. it is the camera-to-world pose, the one the
// TUM trajectory format stores. Composition reads left to right: T_a_c = T_a_b * T_b_c.
// Camera frames are OpenCV's: x right, y down, z forward (optical axis). Units are metres and seconds.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace mmvo {

using Isometry3 = Eigen::Isometry3d;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
// Covariance of a pose perturbation xi = (rho [m], phi [rad]) (the estimators say which one).
using PoseCovariance = Eigen::Matrix<double, 6, 6>;

// The angle constants' one home. DegToRad(x) is (x * pi) / 180, evaluated in that order, and
// RadToDeg(x) is x * (180 / pi).
constexpr double kPi = 3.14159265358979323846;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// A pose with its timestamp (seconds). `T_world_cam` is camera-to-world.
struct StampedPose {
  double timestamp_s = 0.0;
  Isometry3 T_world_cam = Isometry3::Identity();
};

using Trajectory = std::vector<StampedPose>;

// Builds an isometry from a translation and a (not necessarily normalised) quaternion.
Isometry3 MakeIsometry(const Quat& q, const Vec3& t);

// Rotation angle of an isometry's rotation part, radians in [0, pi].
double RotationAngle(const Isometry3& T);

// exp/log on SO(3): axis-angle vector (radians) <-> rotation matrix.
Mat3 ExpSO3(const Vec3& omega);
Vec3 LogSO3(const Mat3& R);

// Right Jacobian of SO(3) at w: Exp(w + dw) ~ Exp(w) Exp(Jr(w) dw).
Mat3 RightJacobianSO3(const Vec3& w);

// Skew-symmetric matrix [v]x.
Mat3 Skew(const Vec3& v);

}  // namespace mmvo
