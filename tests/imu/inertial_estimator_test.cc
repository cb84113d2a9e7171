#include "mmvo/imu/inertial_estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "mmvo/synth/imu_sim.h"
#include "mmvo/synth/trajectory.h"

namespace mmvo {
namespace {

// The hand-held path with a D435i-like IMU (noise and constant bias as the renderer simulates),
// frames at 30 Hz whose "visual" poses are the truth in the first camera's frame plus noise.
class EstimatorScene {
 public:
  explicit EstimatorScene(double duration_s, uint32_t seed = 7)
      : traj_(TrajectoryOptions{}, 0.0),
        imu_(SimulateImu(traj_, 0.0, duration_s + 0.1, ImuSimOptions{}, seed)),
        T_cam0_world_(traj_.Pose(0.0).inverse()),
        rng_(seed) {}

  Isometry3 TruePose(double t) const { return T_cam0_world_ * traj_.Pose(t); }
  // A visual pose: 0.5 mm and 0.03 degree of noise per axis.
  Isometry3 VisualPose(double t) {
    std::normal_distribution<double> n(0.0, 1.0);
    Isometry3 T = TruePose(t);
    const Vec3 dr(n(rng_), n(rng_), n(rng_)), dt(n(rng_), n(rng_), n(rng_));
    T.linear() = T.linear() * ExpSO3(dr * (0.03 * M_PI / 180.0));
    T.translation() += dt * 0.0005;
    return T;
  }
  Vec3 GravityInOrigin() const { return T_cam0_world_.linear() * Vec3(0, 0, -1); }
  // Hands the estimator the samples up to (and the first after) t.
  void FeedUntil(InertialEstimator* e, double t) {
    while (next_ < imu_.size()) {
      e->AddSample(imu_[next_]);
      if (imu_[next_++].timestamp_s >= t) break;
    }
  }

 private:
  SyntheticTrajectory traj_;
  ImuSamples imu_;
  Isometry3 T_cam0_world_;
  std::mt19937 rng_;
  size_t next_ = 0;
};

constexpr double kFrameDt = 1.0 / 30.0;

TEST(InertialEstimator, EstimatesGyroBiasAndGravityFromVisualPoses) {
  EstimatorScene scene(10.5);
  InertialEstimator est{ImuOptions{}};
  for (int k = 0; k * kFrameDt <= 10.0; ++k) {
    const double t = k * kFrameDt;
    scene.FeedUntil(&est, t);
    est.BeginFrame(t);
    est.EndFrame(t, scene.VisualPose(t), true);
  }
  const ImuStatus s = est.Status();
  const Vec3 truth = ImuSimOptions{}.GyroBias();
  ASSERT_TRUE(s.gyro_bias_estimated);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(s.gyro_bias[a] - truth[a]), std::max(0.1 * std::abs(truth[a]), 0.001))
        << "axis " << a << ": " << s.gyro_bias.transpose() << " vs " << truth.transpose();
  }
  ASSERT_TRUE(s.gravity_known);
  const double angle_deg =
      std::acos(std::clamp(s.gravity_in_origin.dot(scene.GravityInOrigin()), -1.0, 1.0)) * 180 / M_PI;
  EXPECT_LT(angle_deg, 1.0) << s.gravity_in_origin.transpose();
  EXPECT_GT(s.init_time_s, 0.5);
  EXPECT_LT(s.init_time_s, 2.5);
  EXPECT_EQ(s.samples.Rejected(), 0);
  EXPECT_TRUE(s.used);
}

TEST(InertialEstimator, BridgesASecondWithoutVision) {
  EstimatorScene scene(8.0);
  InertialEstimator est{ImuOptions{}};
  double max_err = 0.0, sum_sq = 0.0;
  int predicted = 0;
  for (int k = 0; k * kFrameDt <= 7.0; ++k) {
    const double t = k * kFrameDt;
    scene.FeedUntil(&est, t);
    const bool imu = est.BeginFrame(t);
    const bool blackout = t >= 5.0 && t < 6.0;
    if (!blackout) {
      est.EndFrame(t, scene.VisualPose(t), true);
      continue;
    }
    ASSERT_TRUE(imu) << t;
    Isometry3 T;
    bool full = false;
    ASSERT_TRUE(est.Predict(Isometry3::Identity(), &T, &full));
    ASSERT_TRUE(full) << "gravity and velocity should be known after 5 s";
    const double err = (T.translation() - scene.TruePose(t).translation()).norm();
    max_err = std::max(max_err, err);
    sum_sq += err * err;
    ++predicted;
    EXPECT_LT(RotationAngle(T.inverse() * scene.TruePose(t)) * 180 / M_PI, 0.3) << t;
    est.EndFrame(t, T, false);
    EXPECT_TRUE(est.BridgedSinceVisual());
  }
  EXPECT_EQ(predicted, 30);
  EXPECT_EQ(est.Status().predicted_frames, 30);
  EXPECT_LT(max_err, 0.02);
  EXPECT_LT(std::sqrt(sum_sq / predicted), 0.01);
}

// The gyro-only rotation between frames (the CME prior and the window BA's rotation terms): to the
// current frame and between two recorded ones, within what the bias and noise allow.
TEST(InertialEstimator, GyroRotationBetweenFramesMatchesTheTruth) {
  EstimatorScene scene(4.0);
  InertialEstimator est{ImuOptions{}};
  const int last = 90;  // t = 3 s
  for (int k = 0; k <= last; ++k) {
    const double t = k * kFrameDt;
    scene.FeedUntil(&est, t);
    est.BeginFrame(t);
    if (k < last) est.EndFrame(t, scene.VisualPose(t), true);
  }
  const double t_now = last * kFrameDt, t_a = 60 * kFrameDt, t_b = 75 * kFrameDt;
  Mat3 R, cov;
  ASSERT_TRUE(est.GyroRotationBetween(t_a, t_now, &R, &cov));  // t_now: BeginFrame's
  const Mat3 truth = scene.TruePose(t_a).linear().transpose() * scene.TruePose(t_now).linear();
  EXPECT_GT(LogSO3(truth).norm() * 180 / M_PI, 3.0);
  EXPECT_LT(LogSO3(R.transpose() * truth).norm() * 180 / M_PI, 0.05);
  EXPECT_GT(cov(0, 0), 0.0);
  ASSERT_TRUE(est.GyroRotationBetween(t_a, t_b, &R, &cov));
  const Mat3 truth_ab = scene.TruePose(t_a).linear().transpose() * scene.TruePose(t_b).linear();
  EXPECT_LT(LogSO3(R.transpose() * truth_ab).norm() * 180 / M_PI, 0.05);
  EXPECT_FALSE(est.GyroRotationBetween(t_a + 0.001, t_b, &R, &cov));  // no frame there
}

// Gravity alignment of an origin's output: the mean accelerometer over the second before a frame,
// rotated into it by the gyro, gives the camera's up direction while the camera walks and turns.
TEST(InertialEstimator, GravityAlignmentFindsUpWhileMoving) {
  EstimatorScene scene(4.0);
  InertialEstimator est{ImuOptions{}};
  Mat3 R;
  scene.FeedUntil(&est, 0.5);
  EXPECT_FALSE(est.GravityAlignment(1.0, 0.4, &R));  // no samples in [0.6, 1.0] yet
  for (int k = 0; k * kFrameDt <= 3.0; ++k) {
    const double t = k * kFrameDt;
    scene.FeedUntil(&est, t);
    est.BeginFrame(t);
    est.EndFrame(t, scene.VisualPose(t), true);
  }
  const double t = 90 * kFrameDt;
  ASSERT_TRUE(est.GravityAlignment(t, 1.0, &R));
  const Vec3 up_truth = scene.TruePose(t).linear().transpose() * -scene.GravityInOrigin();
  const Vec3 up = R.row(2).transpose();  // the aligned frame's z in camera coordinates
  const double angle_deg = std::acos(std::clamp(up.dot(up_truth), -1.0, 1.0)) * 180 / M_PI;
  std::cout << "gravity alignment: up off by " << angle_deg << " deg\n";
  // What is left is the walk's mean acceleration over the window and the accelerometer bias
  // (measured 1.35 deg: 0.2 m/s^2 of the 9.81).
  EXPECT_LT(angle_deg, 2.0);
  EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-9);
  // x is the optical axis made horizontal: no vertical part, same heading.
  const Vec3 x_in_cam = R.row(0).transpose();
  EXPECT_NEAR(x_in_cam.dot(up), 0.0, 1e-9);
  EXPECT_GT(x_in_cam.z(), 0.5);
}

TEST(InertialEstimator, WithoutSamplesItPredictsNothing) {
  InertialEstimator est{ImuOptions{}};
  EXPECT_FALSE(est.BeginFrame(0.0));
  est.EndFrame(0.0, Isometry3::Identity(), true);
  EXPECT_FALSE(est.BeginFrame(0.033));
  Isometry3 T;
  EXPECT_FALSE(est.Predict(Isometry3::Identity(), &T, nullptr));
  EXPECT_FALSE(est.Status().used);
}

TEST(InertialEstimator, ANewOriginKeepsTheBias) {
  EstimatorScene scene(6.0);
  InertialEstimator est{ImuOptions{}};
  for (int k = 0; k * kFrameDt <= 5.0; ++k) {
    const double t = k * kFrameDt;
    scene.FeedUntil(&est, t);
    est.BeginFrame(t);
    est.EndFrame(t, scene.VisualPose(t), true);
  }
  const Vec3 bias = est.Status().gyro_bias;
  ASSERT_TRUE(est.Status().gravity_known);
  est.Reset();
  EXPECT_FALSE(est.Status().gravity_known);
  EXPECT_EQ(est.Status().gyro_bias, bias);
  Isometry3 T;
  EXPECT_FALSE(est.Predict(Isometry3::Identity(), &T, nullptr));  // no frame in the new origin yet
}

}  // namespace
}  // namespace mmvo
