// Window bundle adjustment on exact synthetic views: perturbed keyframe poses and landmarks return
// to the truth, the gauge is held by the keyframes outside the window (or the oldest), gross
// outliers are reported, and the same problem gives the same result.
#include "mmvo/map/window_ba.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <string>

#include "map/map_scenes.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::AsKeyframe;
using test::MakePointScene;
using test::MakeView;
using test::View;

Isometry3 Pose(double x, double yaw) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = ExpSO3(Vec3(0.0, yaw, 0.0));
  T.translation() = Vec3(x, 0.02 * x, 0.0);
  return T;
}

Isometry3 Perturb(const Isometry3& T, double mm, double mrad, int k) {
  Isometry3 D = Isometry3::Identity();
  D.linear() = ExpSO3(Vec3(0.3, -0.5, 0.8).normalized() * mrad * 1e-3 * (k % 2 ? 1 : -1));
  D.translation() = Vec3(1.0, -0.6, 0.4).normalized() * mm * 1e-3;
  return D * T;
}

// A map of `n` keyframes 8 cm apart along x, each associated with every landmark it sees.
struct Fixture {
  PinholeCamera camera = test::SceneCamera();
  test::PointScene scene = MakePointScene(400);
  std::vector<View> views;
  std::vector<Isometry3> truth;
  LocalMap map;

  // `gyro_sigma_rad` > 0: each keyframe carries the true rotation from the previous one as the
  // gyro's, with that standard deviation.
  explicit Fixture(int n, int window, double gyro_sigma_rad = 0.0) : map(MakeOptions(window), camera, PyramidScale{}) {
    std::map<int, int> landmark_of_point;
    for (int k = 0; k < n; ++k) {
      truth.push_back(Pose(0.08 * k, 0.03 * k));
      views.push_back(MakeView(scene, truth.back(), camera, 100 + k, {}, 4));
    }
    for (int k = 0; k < n; ++k) {
      std::vector<LandmarkMatch> matches;
      for (size_t i = 0; i < views[k].point_of.size(); ++i) {
        const auto it = landmark_of_point.find(views[k].point_of[i]);
        if (it != landmark_of_point.end()) matches.push_back({it->second, {0, static_cast<int>(i)}, 0});
      }
      NewKeyframe nk = AsKeyframe(views[k], k, matches);
      if (gyro_sigma_rad > 0.0 && k > 0) {
        nk.gyro_from = k - 1;
        nk.gyro.enabled = true;
        nk.gyro.R_target_source = truth[k - 1].linear().transpose() * truth[k].linear();
        nk.gyro.sqrt_information = Mat3::Identity() / gyro_sigma_rad;
      }
      map.AddKeyframe(nk);
      const MapKeyframe* kf = map.FindKeyframe(k);
      for (size_t i = 0; i < views[k].point_of.size(); ++i) {
        if (kf->landmark_ids[0][i] >= 0) landmark_of_point.emplace(views[k].point_of[i], kf->landmark_ids[0][i]);
      }
    }
  }
  static MapOptions MakeOptions(int window) {
    MapOptions o;
    o.enabled = true;
    o.ba.window_keyframes = window;
    return o;
  }
};

double TranslationError(const Isometry3& a, const Isometry3& b) { return (a.translation() - b.translation()).norm(); }

// Every test runs with each solver (tracker.map.ba.solver).
class WindowBa : public ::testing::TestWithParam<std::string> {
 protected:
  static MapBaOptions Ba() {
    MapBaOptions o = MapOptions{}.ba;
    o.solver = GetParam();
    return o;
  }
};

TEST_P(WindowBa, RecoversPerturbedPosesWithTheOldestKeyframeFixed) {
  Fixture f(4, 8);
  for (int k = 1; k < 4; ++k) f.map.SetKeyframePose(k, Perturb(f.truth[k], 20.0, 10.0, k));
  const BaProblem p = BuildWindowProblem(f.map, f.camera);
  ASSERT_EQ(p.T_origin_kf.size(), 4u);
  EXPECT_EQ(p.fixed, std::vector<int>{0});  // no observer outside the window: the oldest holds the gauge
  EXPECT_GT(p.landmarks.size(), 200u);
  const BaResult r = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_LT(r.final_cost, 1e-3 * r.initial_cost);
  EXPECT_EQ(r.T_origin_kf.count(0), 0u);
  for (int k = 1; k < 4; ++k) {
    EXPECT_LT(TranslationError(r.T_origin_kf.at(k), f.truth[k]), 2e-4) << "keyframe " << k;
    EXPECT_LT(RotationAngle(r.T_origin_kf.at(k).inverse() * f.truth[k]), 1e-4) << "keyframe " << k;
  }
  EXPECT_TRUE(r.outliers.empty());
  const auto corrections = ApplyWindowResult(r, &f.map);
  EXPECT_EQ(corrections.size(), 3u);
  for (int k = 1; k < 4; ++k) EXPECT_LT(TranslationError(f.map.FindKeyframe(k)->T_origin_kf, f.truth[k]), 2e-4);
}

// The gyro's rotation between consecutive keyframes joins the problem; a very confident one that
// disagrees with the views by 3 mrad is what the solve follows for that pair.
TEST_P(WindowBa, GyroRotationsBetweenKeyframesJoinTheProblem) {
  Fixture f(4, 8, 1e-3);
  for (int k = 1; k < 4; ++k) f.map.SetKeyframePose(k, Perturb(f.truth[k], 20.0, 10.0, k));
  BaProblem p = BuildWindowProblem(f.map, f.camera);
  ASSERT_EQ(p.rotation_priors.size(), 3u);
  EXPECT_EQ(p.rotation_priors[0].from, 0);
  EXPECT_EQ(p.rotation_priors[0].to, 1);
  BaResult r = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(r.success) << r.failure;
  for (int k = 1; k < 4; ++k) {
    EXPECT_LT(RotationAngle(r.T_origin_kf.at(k).inverse() * f.truth[k]), 1e-4) << "keyframe " << k;
  }
  // Keyframe 1's rotation from the gyro 3 mrad off, sigma 1e-7 rad.
  const Mat3 off = ExpSO3(Vec3(0.0, 0.0, 3e-3));
  p.rotation_priors[0].prior.R_target_source = p.rotation_priors[0].prior.R_target_source * off;
  p.rotation_priors[0].prior.sqrt_information = Mat3::Identity() / 1e-7;
  r = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(r.success) << r.failure;
  const Mat3 R_01 = r.T_origin_kf.count(0) ? r.T_origin_kf.at(0).linear() : f.truth[0].linear();
  const Mat3 solved = R_01.transpose() * r.T_origin_kf.at(1).linear();
  EXPECT_LT(LogSO3(solved.transpose() * p.rotation_priors[0].prior.R_target_source).norm(), 1e-5);
}

// While frames are being extracted the solve waits at its iteration boundaries (up to
// extraction_yield_ms an iteration), and goes on after: the result is the one it gives without
// waiting, to the bit; a hold that is never released costs at most the bound per iteration.
TEST_P(WindowBa, AHeldSolveWaitsAndGivesTheSameResult) {
  Fixture f(4, 8, 1e-3);
  for (int k = 1; k < 4; ++k) f.map.SetKeyframePose(k, Perturb(f.truth[k], 20.0, 10.0, k));
  const BaProblem p = BuildWindowProblem(f.map, f.camera);
  MapBaOptions o = Ba();
  const BaResult free_run = SolveWindowBa(o, p);
  ASSERT_TRUE(free_run.success) << free_run.failure;
  ASSERT_GT(free_run.iterations, 0);
  o.extraction_yield_ms = 5.0;
  const std::atomic<int> held{1};
  const BaResult held_run = SolveWindowBa(o, p, nullptr, &held);
  ASSERT_TRUE(held_run.success) << held_run.failure;
  EXPECT_EQ(held_run.iterations, free_run.iterations);
  for (const auto& [id, T] : free_run.T_origin_kf) {
    EXPECT_EQ(held_run.T_origin_kf.at(id).matrix(), T.matrix()) << "keyframe " << id;
  }
  EXPECT_EQ(held_run.landmarks, free_run.landmarks);
  // Every iteration waited its 5 ms (one callback per iteration of each pass).
  EXPECT_GE(held_run.solve_ms, 5.0 * held_run.iterations);
  // Released (0): no wait.
  const std::atomic<int> released{0};
  o.extraction_yield_ms = 1000.0;
  const BaResult released_run = SolveWindowBa(o, p, nullptr, &released);
  EXPECT_EQ(released_run.iterations, free_run.iterations);
  EXPECT_LT(released_run.solve_ms, 1000.0);
}

TEST_P(WindowBa, KeyframesOutsideTheWindowAreFixed) {
  Fixture f(5, 2);
  const BaProblem p = BuildWindowProblem(f.map, f.camera);
  EXPECT_EQ(p.newest_keyframe, 4);
  // Keyframes 3 and 4 are optimised; the older ones that observe their landmarks are fixed.
  EXPECT_EQ(p.fixed, (std::vector<int>{0, 1, 2}));
  const BaResult r = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.T_origin_kf.size(), 2u);
  for (const auto& [id, T] : r.T_origin_kf) EXPECT_LT(TranslationError(T, f.truth[id]), 1e-4);
}

TEST_P(WindowBa, ReportsGrossOutliersAndDropsThemFromTheMap) {
  Fixture f(4, 8);
  // Ten landmarks of keyframe 3 get a wrong feature: its observation lies 40 px away.
  BaProblem p = BuildWindowProblem(f.map, f.camera);
  int corrupted = 0;
  std::vector<std::pair<int, int>> expected;
  for (BaObservation& o : p.observations) {
    if (o.keyframe_id != 3 || corrupted >= 10) continue;
    o.normalised += Vec2(40.0 / 525.0, 0.0);
    expected.emplace_back(o.landmark_id, o.keyframe_id);
    ++corrupted;
  }
  const BaResult r = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(r.success) << r.failure;
  for (const auto& e : expected) {
    EXPECT_NE(std::find(r.outliers.begin(), r.outliers.end(), e), r.outliers.end());
  }
  EXPECT_EQ(r.outliers.size(), expected.size());
  for (int k = 1; k < 4; ++k) EXPECT_LT(TranslationError(r.T_origin_kf.at(k), f.truth[k]), 2e-4);
  ApplyWindowResult(r, &f.map);
  for (const auto& [landmark, keyframe] : expected) {
    const Landmark* lm = f.map.FindLandmark(landmark);
    ASSERT_NE(lm, nullptr);
    EXPECT_FALSE(lm->ObservedBy(keyframe));
  }
}

TEST_P(WindowBa, TheSameProblemGivesTheSameResult) {
  Fixture f(4, 8);
  for (int k = 1; k < 4; ++k) f.map.SetKeyframePose(k, Perturb(f.truth[k], 15.0, 5.0, k));
  const BaProblem p = BuildWindowProblem(f.map, f.camera);
  const BaResult a = SolveWindowBa(Ba(), p), b = SolveWindowBa(Ba(), p);
  ASSERT_TRUE(a.success && b.success);
  for (const auto& [id, T] : a.T_origin_kf) EXPECT_TRUE(T.matrix() == b.T_origin_kf.at(id).matrix());
  for (const auto& [id, x] : a.landmarks) EXPECT_TRUE(x == b.landmarks.at(id));
}

TEST_P(WindowBa, ACancelledSolveReportsNoResult) {
  Fixture f(3, 8);
  const std::atomic<bool> cancel{true};
  const BaResult r = SolveWindowBa(Ba(), BuildWindowProblem(f.map, f.camera), &cancel);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "cancelled");
}

INSTANTIATE_TEST_SUITE_P(Solvers, WindowBa, ::testing::Values("schur_lm", "ceres"));

// MMVO's own solver and Ceres on one problem (perturbed poses and landmarks, the gyro's
// rotations, ten gross outliers): the same outliers, the same cost and the same poses to the
// solvers' tolerances.
TEST(WindowBaSolvers, OwnSolverAgreesWithCeres) {
  Fixture f(6, 4, 2e-3);
  for (int k = 1; k < 6; ++k) f.map.SetKeyframePose(k, Perturb(f.truth[k], 20.0, 10.0, k));
  BaProblem p = BuildWindowProblem(f.map, f.camera);
  ASSERT_EQ(p.fixed, (std::vector<int>{0, 1}));
  int corrupted = 0;
  for (BaObservation& o : p.observations) {
    if (o.keyframe_id == 4 && corrupted < 10) o.normalised += Vec2(30.0 / 525.0, 0.0), ++corrupted;
  }
  for (auto& [id, x] : p.landmarks) x += Vec3(0.004, -0.003, 0.006) * ((id % 3) - 1.0);
  MapBaOptions o = MapOptions{}.ba;
  o.second_pass_iterations = 100;  // both converge (else they stop at different points of their paths)
  o.solver = "schur_lm";
  const BaResult own = SolveWindowBa(o, p);
  o.solver = "ceres";
  const BaResult ceres = SolveWindowBa(o, p);
  ASSERT_TRUE(own.success) << own.failure;
  ASSERT_TRUE(ceres.success) << ceres.failure;
  EXPECT_NEAR(own.initial_cost, ceres.initial_cost, 1e-9 * ceres.initial_cost);
  EXPECT_NEAR(own.final_cost, ceres.final_cost, 1e-6 * ceres.initial_cost);
  EXPECT_LT(own.iterations, o.first_pass_iterations + o.second_pass_iterations);
  EXPECT_EQ(own.outliers, ceres.outliers);
  ASSERT_EQ(own.T_origin_kf.size(), 4u);
  // Both stop when the cost changes by 1e-6 of itself, a few microns apart along the valley.
  for (const auto& [id, T] : ceres.T_origin_kf) {
    EXPECT_LT(TranslationError(own.T_origin_kf.at(id), T), 2e-5) << "keyframe " << id;
    EXPECT_LT(RotationAngle(own.T_origin_kf.at(id).inverse() * T), 1e-5) << "keyframe " << id;
  }
  // Landmarks: those left with one observation without depth (an outlier dropped) are free along
  // their ray, where the damping alone holds them.
  double worst = 0.0;
  for (const auto& [id, x] : ceres.landmarks) {
    bool lost_one = false;
    for (const auto& [landmark, keyframe] : ceres.outliers) lost_one = lost_one || landmark == id;
    if (!lost_one) worst = std::max(worst, (own.landmarks.at(id) - x).norm());
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(WindowBaSolvers, AnUnknownSolverIsAConfigErrorNamingTheKey) {
  MapOptions o;
  o.ba.solver = "gauss_newton";
  try {
    o.Validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.map.ba.solver"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
