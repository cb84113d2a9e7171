#include "mmvo/synth/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/synth/scene.h"

namespace mmvo {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SyntheticTrajectory Make(const std::string& type, double speed = 1.0) {
  TrajectoryOptions o;
  o.type = type;
  o.speed_scale = speed;
  return SyntheticTrajectory(o, 100.0);
}

class BothTrajectories : public ::testing::TestWithParam<std::string> {};

TEST_P(BothTrajectories, DerivativesMatchFiniteDifferencesOfThePose) {
  for (double speed : {1.0, 2.5}) {
    const SyntheticTrajectory traj = Make(GetParam(), speed);
    const double h = 1e-4;
    for (double t = 100.0; t < 160.0; t += 3.7) {
      const TrajectoryState s = traj.State(t);
      const Vec3 p0 = traj.Pose(t - h).translation(), p1 = s.T_world_cam.translation(),
                 p2 = traj.Pose(t + h).translation();
      EXPECT_LT((s.velocity_world_m_s - (p2 - p0) / (2 * h)).norm(), 1e-6) << "t=" << t;
      EXPECT_LT((s.acceleration_world_m_s2 - (p2 - 2 * p1 + p0) / (h * h)).norm(), 2e-3) << "t=" << t;
      // Body rate in the camera frame: R(t)^T R(t + h) = Exp(omega h) for small h.
      const Mat3 dR = traj.Pose(t - h).linear().transpose() * traj.Pose(t + h).linear();
      EXPECT_LT((s.angular_velocity_cam_rad_s - LogSO3(dR) / (2 * h)).norm(), 1e-6) << "t=" << t;
    }
  }
}

TEST_P(BothTrajectories, StaysInsideTheRoomAndClearOfFurniture) {
  const Scene scene(1);
  const SyntheticTrajectory traj = Make(GetParam());
  double min_wall = 1e9, min_box = 1e9;
  for (double t = 100.0; t < 700.0; t += 0.05) {
    const Vec3 p = traj.Pose(t).translation();
    min_wall = std::min({min_wall, p.x(), p.y(), Scene::kRoomX - p.x(), Scene::kRoomY - p.y()});
    for (const SceneBox& b : scene.boxes()) {
      min_box = std::min(min_box, (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero()).norm());
    }
    ASSERT_GT(p.z(), 0.3) << "t=" << t;
    ASSERT_LT(p.z(), Scene::kRoomZ - 0.8) << "t=" << t;
  }
  std::cout << GetParam() << ": closest to a wall " << min_wall << " m, to furniture " << min_box << " m\n";
  EXPECT_GT(min_wall, 1.0);
  EXPECT_GT(min_box, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Synth, BothTrajectories, ::testing::Values("handheld", "planar"));

TEST(Trajectory, HandheldMovesLikeAHandHeldCamera) {
  const SyntheticTrajectory traj = Make("handheld");
  double sum = 0.0, max_speed = 0.0, max_rate = 0.0, z_min = 1e9, z_max = -1e9;
  int n = 0;
  for (double t = 100.0; t < 400.0; t += 0.02, ++n) {
    const TrajectoryState s = traj.State(t);
    sum += s.velocity_world_m_s.norm();
    max_speed = std::max(max_speed, s.velocity_world_m_s.norm());
    max_rate = std::max(max_rate, s.angular_velocity_cam_rad_s.norm());
    z_min = std::min(z_min, s.T_world_cam.translation().z());
    z_max = std::max(z_max, s.T_world_cam.translation().z());
  }
  std::cout << "handheld: mean speed " << sum / n << " m/s, max " << max_speed << " m/s, max rate " << max_rate / kDeg
            << " deg/s, height " << z_min << "-" << z_max << " m\n";
  EXPECT_GT(sum / n, 0.3);
  EXPECT_LT(sum / n, 0.6);
  EXPECT_LT(max_speed, 1.0);
  EXPECT_GT(max_rate, 30 * kDeg);
  EXPECT_LT(max_rate, 70 * kDeg);
  EXPECT_GT(z_min, 1.1);
  EXPECT_LT(z_max, 1.7);
}

TEST(Trajectory, PlanarKeepsHeightRollAndPitchAndLooksWhereItDrives) {
  const SyntheticTrajectory traj = Make("planar");
  double sum = 0.0, max_rate = 0.0;
  int n = 0;
  for (double t = 100.0; t < 300.0; t += 0.1, ++n) {
    const TrajectoryState s = traj.State(t);
    const Mat3 R = s.T_world_cam.linear();
    EXPECT_NEAR(s.T_world_cam.translation().z(), 0.4, 1e-12);
    // Camera y (down) is world -z: no roll, no pitch; the optical axis is horizontal.
    EXPECT_LT((R.col(1) - Vec3(0, 0, -1)).norm(), 1e-12);
    EXPECT_NEAR(R.col(2).z(), 0.0, 1e-12);
    EXPECT_NEAR(s.velocity_world_m_s.z(), 0.0, 1e-12);
    EXPECT_NEAR(s.acceleration_world_m_s2.z(), 0.0, 1e-12);
    // Only yaw rate: the body rate is along camera y (world z).
    EXPECT_NEAR(s.angular_velocity_cam_rad_s.x(), 0.0, 1e-12);
    EXPECT_NEAR(s.angular_velocity_cam_rad_s.z(), 0.0, 1e-12);
    const Vec3 heading = s.velocity_world_m_s.normalized();
    EXPECT_GT(R.col(2).dot(heading), 1.0 - 1e-9) << "t=" << t;
    sum += s.velocity_world_m_s.norm();
    max_rate = std::max(max_rate, s.angular_velocity_cam_rad_s.norm());
  }
  std::cout << "planar: mean speed " << sum / n << " m/s, max yaw rate " << max_rate / kDeg << " deg/s\n";
  EXPECT_GT(sum / n, 0.25);
  EXPECT_LT(sum / n, 0.5);
  EXPECT_LT(max_rate, 60 * kDeg);
}

TEST(Trajectory, SpeedScaleRunsThePathFaster) {
  const SyntheticTrajectory slow = Make("handheld", 1.0), fast = Make("handheld", 2.0);
  for (double dt : {0.0, 1.5, 7.0}) {
    const TrajectoryState a = slow.State(100.0 + 2 * dt), b = fast.State(100.0 + dt);
    EXPECT_LT((a.T_world_cam.translation() - b.T_world_cam.translation()).norm(), 1e-12);
    EXPECT_LT((2 * a.velocity_world_m_s - b.velocity_world_m_s).norm(), 1e-12);
    EXPECT_LT((4 * a.acceleration_world_m_s2 - b.acceleration_world_m_s2).norm(), 1e-12);
    EXPECT_LT((2 * a.angular_velocity_cam_rad_s - b.angular_velocity_cam_rad_s).norm(), 1e-12);
  }
}

TEST(Trajectory, TimeOffsetStartsElsewhereOnThePath) {
  TrajectoryOptions o;
  o.time_offset_s = 10.0;
  const SyntheticTrajectory shifted(o, 100.0);
  const SyntheticTrajectory plain = Make("handheld");
  EXPECT_LT((shifted.Pose(100.0).translation() - plain.Pose(110.0).translation()).norm(), 1e-12);
}

TEST(Trajectory, RotationBurstsReachThePeakRateAndTurnBack) {
  TrajectoryOptions o;
  o.rotation_bursts.period_s = 2.0;
  o.rotation_bursts.first_s = 1.0;
  o.rotation_bursts.duration_s = 0.4;
  o.rotation_bursts.peak_deg_s = 360.0;
  for (double speed : {1.0, 1.7}) {
    o.speed_scale = speed;
    const SyntheticTrajectory bursts(o, 100.0);
    TrajectoryOptions calm_options = o;
    calm_options.rotation_bursts.period_s = 0.0;
    const SyntheticTrajectory calm(calm_options, 100.0);
    // Derivatives stay exact through a burst.
    const double h = 1e-5;
    for (double t = 100.9; t < 106.0; t += 0.037) {
      const Mat3 dR = bursts.Pose(t - h).linear().transpose() * bursts.Pose(t + h).linear();
      ASSERT_LT((bursts.State(t).angular_velocity_cam_rad_s - LogSO3(dR) / (2 * h)).norm(), 1e-5) << "t=" << t;
      EXPECT_LT((bursts.Pose(t).translation() - calm.Pose(t).translation()).norm(), 1e-12);
    }
    // Peak of the first burst (its middle): at least the burst rate on top of the walk's sway.
    const double peak = bursts.State(101.2).angular_velocity_cam_rad_s.norm();
    EXPECT_GT(peak, 300 * kDeg) << peak / kDeg;
    // After the first burst the view is turned by peak * duration / 2 = 72 deg; after the second
    // it is back.
    const auto angle = [&](double t) {
      return LogSO3(calm.Pose(t).linear().transpose() * bursts.Pose(t).linear()).norm() / kDeg;
    };
    EXPECT_LT(angle(100.9), 1e-9);
    EXPECT_NEAR(angle(102.0), 72.0, 1e-6);
    EXPECT_LT(angle(104.0), 1e-6);
  }
  o.rotation_bursts.period_s = 0.3;  // shorter than a burst
  EXPECT_THROW(SyntheticTrajectory(o, 0.0), ConfigError);
}

TEST(Trajectory, UnknownTypeNamesTheKey) {
  TrajectoryOptions o;
  try {
    ApplyYamlText("type: spiral\n", "test.yaml", VisitOf(&o));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.yaml: type"), std::string::npos) << what;
    EXPECT_NE(what.find("handheld"), std::string::npos) << what;
  }
  o.speed_scale = 0.0;
  EXPECT_THROW(SyntheticTrajectory(o, 0.0), ConfigError);
}

}  // namespace
}  // namespace mmvo
