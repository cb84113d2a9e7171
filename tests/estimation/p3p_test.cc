#include "estimation/p3p.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace mmvo {
namespace {

using p3p_internal::SolveP3P;

// Largest difference between two poses: rotation [rad] and translation relative to the scene.
double PoseError(const Isometry3& A, const Isometry3& B) {
  const double rot = RotationAngle(A.inverse() * B);
  const double trans = (A.translation() - B.translation()).norm() / (1.0 + B.translation().norm());
  return std::max(rot, trans);
}

struct Case {
  Vec3 x[3];
  Vec3 y[3];
  Isometry3 T;  // T_cam_world
};

Case RandomCase(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-3.1, 3.1), depth(0.5, 8.0);
  Case c;
  const Vec3 axis = Vec3(u(*rng), u(*rng), u(*rng)).normalized();
  const double a = angle(*rng);
  const double tx = u(*rng), ty = u(*rng), tz = u(*rng);
  c.T = MakeIsometry(Quat(Eigen::AngleAxisd(a, axis)), 2.0 * Vec3(tx, ty, tz));
  for (int i = 0; i < 3; ++i) {
    // A point in front of the camera inside a 90° field of view, then into the world.
    const double z = depth(*rng);
    const double px = u(*rng), py = u(*rng);
    const Vec3 p_cam(px * z, py * z, z);
    c.x[i] = c.T.inverse() * p_cam;
    c.y[i] = p_cam / p_cam.z();
  }
  return c;
}

TEST(P3P, RecoversTheTruePoseAmongItsSolutions) {
  std::mt19937 rng(7);
  int found = 0, total = 0, degenerate = 0, solutions = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Case c = RandomCase(&rng);
    // Nearly collinear triples or nearly coincident rays are ill-posed: counted apart.
    const Vec3 n = (c.x[1] - c.x[0]).cross(c.x[2] - c.x[0]);
    const double spread = n.norm() / std::max((c.x[1] - c.x[0]).squaredNorm(), (c.x[2] - c.x[0]).squaredNorm());
    if (spread < 0.05) {
      ++degenerate;
      continue;
    }
    ++total;
    Isometry3 poses[4];
    const int k = SolveP3P(c.x, c.y, poses);
    solutions += k;
    double best = 1e9;
    for (int i = 0; i < k; ++i) {
      best = std::min(best, PoseError(poses[i], c.T));
      // Every solution explains the three observations exactly and lies in front of the camera.
      for (int j = 0; j < 3; ++j) {
        const Vec3 p = poses[i] * c.x[j];
        EXPECT_GT(p.z(), 0.0);
        EXPECT_NEAR(p.x() / p.z(), c.y[j].x(), 1e-6 * (1.0 + std::abs(c.y[j].x())));
        EXPECT_NEAR(p.y() / p.z(), c.y[j].y(), 1e-6 * (1.0 + std::abs(c.y[j].y())));
      }
    }
    if (best < 1e-6) ++found;
    worst = std::max(worst, std::min(best, 1.0));
  }
  std::printf("P3P: true pose found in %d of %d cases (%.4f %%), %.2f solutions per case, %d ill-posed skipped\n",
              found, total, 100.0 * found / total, double(solutions) / total, degenerate);
  EXPECT_GE(found, static_cast<int>(0.999 * total));
}

TEST(P3P, DegenerateInputGivesNoPose) {
  Isometry3 poses[4];
  const Vec3 collinear[3] = {Vec3(0, 0, 2), Vec3(0.5, 0, 2), Vec3(1, 0, 2)};
  const Vec3 rays[3] = {Vec3(0, 0, 1), Vec3(0.25, 0, 1), Vec3(0.5, 0, 1)};
  EXPECT_EQ(SolveP3P(collinear, rays, poses), 0);
  const Vec3 points[3] = {Vec3(0, 0, 2), Vec3(1, 0, 2), Vec3(0, 1, 2)};
  const Vec3 zero_ray[3] = {Vec3(0, 0, 0), Vec3(0.5, 0, 1), Vec3(0, 0.5, 1)};
  EXPECT_EQ(SolveP3P(points, zero_ray, poses), 0);
  const Vec3 same_point[3] = {Vec3(0, 0, 2), Vec3(0, 0, 2), Vec3(0, 1, 2)};
  EXPECT_EQ(SolveP3P(same_point, rays, poses), 0);
}

TEST(P3P, MatchesASimpleKnownPose) {
  // The identity camera looking at three points 2 m away: the true pose is among the solutions.
  const Vec3 x[3] = {Vec3(-0.5, -0.3, 2.0), Vec3(0.6, -0.2, 2.2), Vec3(0.1, 0.5, 1.8)};
  Vec3 y[3];
  for (int i = 0; i < 3; ++i) y[i] = x[i] / x[i].z();
  Isometry3 poses[4];
  const int k = SolveP3P(x, y, poses);
  ASSERT_GE(k, 1);
  double best = 1e9;
  for (int i = 0; i < k; ++i) best = std::min(best, PoseError(poses[i], Isometry3::Identity()));
  EXPECT_LT(best, 1e-9);
}

}  // namespace
}  // namespace mmvo
