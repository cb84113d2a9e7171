// EstimatePoseCme: PnP-RANSAC followed by CME in the sequential and joint arrangements, and the gated
// refinement that the joint arrangement and map tracking use.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>

#include "estimation/cme_scene.h"
#include "mmvo/estimation/cme.h"

namespace mmvo::cme_test {
namespace {

TEST(Cme, BothArrangementsRecoverPoseWithOutliers) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.2, 0.5, 9);
  const PinholeCamera cam(test::TumFr1Camera());
  for (const char* mode : {"sequential", "joint"}) {
    SCOPED_TRACE(mode);
    CmeOptions o;
    o.mode = mode;
    Isometry3 T;
    CmeReport r;
    PnpReport pnp;
    ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(3.0, 0.08), &T, &r, &pnp));
    ASSERT_TRUE(r.success) << r.failure;
    EXPECT_EQ(r.mode, mode);
    std::cout << "  " << mode << ": rot " << RotErrDeg(T) << " deg, trans " << TransErrM(T) * 1000 << " mm, "
              << r.num_inlier_points << "p/" << r.num_inlier_lines << "l inliers\n";
    EXPECT_LT(RotErrDeg(T), 0.2);
    EXPECT_LT(TransErrM(T), 0.005);
    if (std::string(mode) == "joint") {
      // The gate removed the outlier lines (a random segment rarely fits within gate_px).
      const int true_lines = static_cast<int>(std::count(s.line_outlier.begin(), s.line_outlier.end(), false));
      EXPECT_GE(r.num_lines, true_lines - 2);
      EXPECT_LE(r.num_lines, true_lines + 3);
    } else {
      EXPECT_EQ(r.num_lines, 100);  // sequential: all lines, the robust loss alone handles outliers
      EXPECT_EQ(r.num_points, pnp.num_inliers);
    }
    for (int i : r.inlier_points) EXPECT_LT(i, 300);
    int wrong = 0;
    for (int i : r.inlier_points) wrong += s.point_outlier[i];
    EXPECT_LE(wrong, 5);
  }
}

// The gated refinement on its own: outliers beyond the gate leave before the final pass, the
// inliers index the input, and EstimatePoseCme's joint mode is it (started from the better of the
// prior and the PnP pose): from the same start both give the same pose, bit for bit.
TEST(Cme, GatedRefinementDropsOutliersAndIsTheJointArrangement) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.2, 0.5, 9);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  o.mode = "joint";
  Isometry3 T = Perturbed(1.0, 0.02);
  CmeReport r;
  ASSERT_TRUE(RefinePoseGated(o, o.gate_px, s.input, cam, &T, &r)) << r.failure;
  EXPECT_TRUE(r.success);
  EXPECT_LT(RotErrDeg(T), 0.2);
  EXPECT_LT(TransErrM(T), 0.005);
  int wrong = 0;
  for (int i : r.inlier_points) {
    ASSERT_LT(i, 300);
    wrong += s.point_outlier[i];
  }
  EXPECT_LE(wrong, 5);
  const int true_points = static_cast<int>(std::count(s.point_outlier.begin(), s.point_outlier.end(), false));
  EXPECT_LE(r.num_points, true_points + 5) << "the gate let outliers into the final pass";

  // Joint mode with PnP failing (a prior far better than anything PnP finds is not needed: with
  // PnP disabled by min_inliers above the point count, the prior is the start).
  PnpRansacOptions no_pnp;
  no_pnp.min_inliers = 1000;
  Isometry3 T_joint = Isometry3::Identity();
  CmeReport joint;
  PnpReport pnp;
  ASSERT_TRUE(EstimatePoseCme(o, no_pnp, s.input, cam, Perturbed(1.0, 0.02), &T_joint, &joint, &pnp));
  EXPECT_TRUE(joint.started_from_prior);
  EXPECT_TRUE(T_joint.matrix() == T.matrix()) << "joint mode is the gated refinement from its start";
  EXPECT_EQ(joint.inlier_points, r.inlier_points);

  // A gate nothing passes: a named failure, the pose untouched.
  Isometry3 T_tight = Perturbed(1.0, 0.02);
  const Isometry3 before = T_tight;
  CmeReport tight;
  EXPECT_FALSE(RefinePoseGated(o, 1e-6, s.input, cam, &T_tight, &tight));
  EXPECT_NE(tight.failure.find("after gating"), std::string::npos) << tight.failure;
  EXPECT_TRUE(T_tight.matrix() == before.matrix());
}

// Too few points for PnP-RANSAC: sequential cannot run, joint carries the frame on its lines.
TEST(Cme, JointRecoversWhenPnpFails) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 8, 80, 0.0, 0.5, 10);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  Isometry3 T = Isometry3::Identity();
  CmeReport r;
  PnpReport pnp;
  EXPECT_FALSE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1.0, 0.02), &T, &r, &pnp));
  EXPECT_NE(r.failure.find("PnP-RANSAC failed: no consensus"), std::string::npos) << r.failure;
  o.mode = "joint";
  ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1.0, 0.02), &T, &r, &pnp));
  EXPECT_FALSE(pnp.success);
  EXPECT_TRUE(r.started_from_prior);
  EXPECT_LT(RotErrDeg(T), 0.2);
  EXPECT_LT(TransErrM(T), 0.005);
}

TEST(Cme, DisabledReturnsPnpPose) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 100, 10, 0.0, 0.5, 11);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  o.enabled = false;
  Isometry3 T, T_pnp;
  CmeReport r;
  PnpReport pnp;
  ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1, 0.02), &T, &r, &pnp));
  ASSERT_TRUE(EstimatePosePnpRansac(PnpRansacOptions{}, s.input.points_source, s.input.pixels_target, cam,
                                    Perturbed(1, 0.02), &T_pnp, &pnp));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "disabled");
  EXPECT_EQ(T.matrix(), T_pnp.matrix());
}

// Keyframe depth noise (2 % of depth, like a structured-light sensor at range) on points and line
// endpoints, 20 % outliers, 20 draws: mean pose errors of PnP-RANSAC alone and of both arrangements.
// CME adds the lines' independent evidence, so both arrangements must beat PnP-RANSAC alone clearly
// in rotation and translation (measured: rotation 0.024 against 0.030 deg, translation 1.61 against 1.83 mm).
TEST(Cme, BothArrangementsBeatPnpAloneUnderDepthNoise) {
  const PinholeCamera cam(test::TumFr1Camera());
  const int draws = 20;
  double rot[3] = {0, 0, 0}, trans[3] = {0, 0, 0};
  for (int k = 0; k < draws; ++k) {
    Scene s = MakeScene(cam, 150, 60, 0.2, 0.7, 200 + k);
    std::mt19937 rng(300 + k);
    std::normal_distribution<double> depth(0.0, 0.02);
    for (Vec3& X : s.input.points_source) X *= 1.0 + depth(rng);
    for (LineCorrespondence& c : s.input.lines) {
      c.start_source *= 1.0 + depth(rng);
      c.end_source *= 1.0 + depth(rng);
    }
    const Isometry3 prior = Perturbed(2.0, 0.04);
    Isometry3 T;
    PnpReport pnp;
    ASSERT_TRUE(
        EstimatePosePnpRansac(PnpRansacOptions{}, s.input.points_source, s.input.pixels_target, cam, prior, &T, &pnp));
    rot[0] += RotErrDeg(T) / draws;
    trans[0] += TransErrM(T) / draws;
    const char* modes[2] = {"sequential", "joint"};
    for (int m = 0; m < 2; ++m) {
      CmeOptions o;
      o.mode = modes[m];
      CmeReport r;
      ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, prior, &T, &r, &pnp));
      EXPECT_TRUE(r.success) << r.failure;
      rot[m + 1] += RotErrDeg(T) / draws;
      trans[m + 1] += TransErrM(T) / draws;
    }
  }
  const char* names[3] = {"pnp-ransac", "sequential", "joint"};
  for (int m = 0; m < 3; ++m) {
    std::cout << "  " << names[m] << ": mean rot " << rot[m] << " deg, mean trans " << trans[m] * 1000 << " mm\n";
    EXPECT_LT(rot[m], 0.5);
    EXPECT_LT(trans[m], 0.02);
  }
  for (int m = 1; m < 3; ++m) {
    EXPECT_LT(rot[m], 0.9 * rot[0]) << names[m] << " must beat PnP-RANSAC alone in rotation";
    EXPECT_LT(trans[m], 0.93 * trans[0]) << names[m] << " must beat PnP-RANSAC alone in translation";
  }
}

TEST(Cme, TimingFor300PointsAnd100Lines) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.1, 0.5, 12);
  const PinholeCamera cam(test::TumFr1Camera());
  const int runs = 20;
  int iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < runs; ++k) {
    Isometry3 T = Perturbed(2.0, 0.05);
    CmeReport r;
    ASSERT_TRUE(RefinePoseCme(CmeOptions{}, s.input, cam, &T, &r));
    iterations += r.iterations;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / runs;
  std::cout << "  RefinePoseCme, 300 points + 100 lines: " << ms << " ms per refinement, " << double(iterations) / runs
            << " iterations\n";
  // Printed, not asserted: speed is the benchmarks' to measure (docs/BENCHMARKS.md); a timed
  // assertion fails under sanitizers and on a loaded machine without saying anything about the code.
  for (const char* mode : {"sequential", "joint"}) {
    CmeOptions o;
    o.mode = mode;
    const auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < runs; ++k) {
      Isometry3 T;
      CmeReport r;
      PnpReport pnp;
      ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(2.0, 0.05), &T, &r, &pnp));
    }
    std::cout << "  EstimatePoseCme (" << mode << ", PnP-RANSAC included): "
              << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count() / runs
              << " ms\n";
  }
}

}  // namespace
}  // namespace mmvo::cme_test
