// The IMU against the camera: a unit or extrinsic mistake is a verdict naming it; good data is not.
#include "mmvo/imu/imu_consistency.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mmvo {
namespace {

Mat3 Rot(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

TEST(ImuConsistency, AGyroThatAgreesWithVisionOrRotatesLittleGivesNoVerdict) {
  ImuConsistency c;
  for (int k = 0; k < 50; ++k) {
    const Vec3 axis(std::sin(k), 1.0, std::cos(k));
    c.AddRotationPair(Rot(0.2, axis), Rot(0.205, axis));   // a frame with noise
    c.AddRotationPair(Rot(0.001, axis), Rot(0.02, axis));  // too small to mean anything
  }
  EXPECT_EQ(c.Verdict(), "");
}

TEST(ImuConsistency, DegreesDeclaredAsRadiansAreNamed) {
  ImuConsistency c;
  for (int k = 0; k < 3 && c.Verdict().empty(); ++k)
    c.AddRotationPair(Rot(0.01, Vec3::UnitY()), Rot(0.573, Vec3::UnitY()));
  EXPECT_NE(c.Verdict().find("deg/s declared as rad/s"), std::string::npos) << c.Verdict();
  ImuConsistency r;
  for (int k = 0; k < 4; ++k) r.AddRotationPair(Rot(0.3, Vec3::UnitX()), Rot(0.3 / 57.3, Vec3::UnitX()));
  EXPECT_NE(r.Verdict().find("rad/s declared as deg/s"), std::string::npos) << r.Verdict();
}

TEST(ImuConsistency, AWrongExtrinsicRotationIsNamed) {
  ImuConsistency c;
  for (int k = 0; k < 4; ++k) c.AddRotationPair(Rot(0.2, Vec3::UnitX()), Rot(0.2, Vec3::UnitZ()));
  EXPECT_NE(c.Verdict().find("T_cam_imu"), std::string::npos) << c.Verdict();
  EXPECT_NE(c.Verdict().find("90 degrees"), std::string::npos) << c.Verdict();
}

TEST(ImuConsistency, OneVisualGlitchIsNotAVerdict) {
  ImuConsistency c;
  for (int k = 0; k < 40; ++k) {
    const bool glitch = k % 10 == 0;
    c.AddRotationPair(Rot(glitch ? 0.6 : 0.2, Vec3::UnitY()), Rot(0.2, Vec3::UnitY()));
  }
  EXPECT_EQ(c.Verdict(), "");
}

TEST(ImuConsistency, TheAccelerometerInGDeclaredAsMetresPerSecondSquaredIsNamed) {
  ImuConsistency c;
  for (int k = 0; k < 500 && c.Verdict().empty(); ++k) c.AddAccelMagnitude(k * 0.005, 1.0);
  EXPECT_NE(c.Verdict().find("g declared as m/s^2"), std::string::npos) << c.Verdict();
  ImuConsistency good;
  for (int k = 0; k < 500; ++k) good.AddAccelMagnitude(k * 0.005, 9.81 + std::sin(k));
  EXPECT_EQ(good.Verdict(), "");
}

// A body turning about x at 1 rad/s with gravity along -y: the gyro carries gravity along.
void Turn(ImuConsistency* c, double gyro_scale) {
  for (int k = 0; k < 400 && c->Verdict().empty(); ++k) {
    const double t = k * 0.005;
    const Vec3 g_world(0, -9.81, 0);
    const Vec3 accel = Rot(t, Vec3::UnitX()).transpose() * -g_world;
    c->AddImuSample(t, Vec3(gyro_scale, 0, 0), accel);
  }
}

TEST(ImuConsistency, TheGyroMustCarryTheAccelerometersGravity) {
  ImuConsistency good;
  Turn(&good, 1.0);
  EXPECT_EQ(good.Verdict(), "");
  ImuConsistency degrees;
  Turn(&degrees, 57.3);
  EXPECT_NE(degrees.Verdict().find("does not carry the accelerometer's gravity"), std::string::npos)
      << degrees.Verdict();
}

}  // namespace
}  // namespace mmvo
