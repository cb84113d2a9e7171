#include "mmvo/eval/rpe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/eval_test_util.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::Deg;
using test::OnClock;
using test::RotX;
using test::RotZ;
using test::Se3;
using test::Trans;

constexpr double kTol = 1e-4;  // the accuracy the evaluation promises, metres / degrees
const RpeDelta kOneFrame{1.0, false};

RpeResult Rpe(const std::vector<Isometry3>& est, const std::vector<Isometry3>& gt, RpeConvention c,
              const RpeDelta& delta = kOneFrame) {
  return ComputeRpe(OnClock(est), OnClock(gt), delta, c);
}

TEST(RpeDelta, ParsesFramesAndSeconds) {
  RpeDelta d = ParseRpeDelta("30f");
  EXPECT_FALSE(d.in_seconds);
  EXPECT_EQ(d.value, 30.0);
  EXPECT_EQ(d.ToString(), "30f");
  d = ParseRpeDelta("1s");
  EXPECT_TRUE(d.in_seconds);
  EXPECT_EQ(d.value, 1.0);
  EXPECT_EQ(d.ToString(), "1s");
  EXPECT_EQ(ParseRpeDelta("0.5s").value, 0.5);
  EXPECT_EQ(ParseRpeDelta("0.5s").ToString(), "0.5s");
  for (const std::string bad : {"3x", "f", "s", "0s", "-1s", "1.5f", "0f", "", "30", "1 s"}) {
    try {
      ParseRpeDelta(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(RpeConvention, Parses) {
  EXPECT_EQ(ParseRpeConvention("evo"), RpeConvention::kEvo);
  EXPECT_EQ(ParseRpeConvention("tum-script"), RpeConvention::kTumScript);
  EXPECT_THROW(ParseRpeConvention("tum"), InvalidInput);
}

TEST(RelativePoseError, ConventionsDifferWhenTheMotionRotates) {
  // Q_rel = (Rz(90), (1,0,0)), P_rel = (I, (0,1,0)).
  // evo: Q_rel^-1 P_rel = (Rz(-90), Rz(-90) ((0,1,0) - (1,0,0))) = (.., (1,1,0)), |t| = sqrt(2).
  // tum: P_rel Q_rel^-1 = (Rz(-90), (0,1,0) - Rz(-90)(1,0,0)) = (.., (0,2,0)), |t| = 2.
  const Isometry3 I = Isometry3::Identity();
  const Isometry3 Q_j = Se3(RotZ(90.0), Vec3(1, 0, 0)), P_j = Trans(0, 1, 0);
  const Isometry3 evo = RelativePoseError(I, P_j, I, Q_j, RpeConvention::kEvo);
  const Isometry3 tum = RelativePoseError(I, P_j, I, Q_j, RpeConvention::kTumScript);
  EXPECT_LT((evo.translation() - Vec3(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((tum.translation() - Vec3(0, 2, 0)).norm(), 1e-12);
  EXPECT_NEAR(RotationAngle(evo), Deg(90.0), 1e-9);
  EXPECT_NEAR(RotationAngle(tum), Deg(90.0), 1e-9);

  // Also through ComputeRpe, and with non-identity first poses (only relative motion counts).
  const Isometry3 A = Se3(RotX(30.0), Vec3(3, 2, 1));
  const RpeResult r_evo = Rpe({A, A * P_j}, {I, Q_j}, RpeConvention::kEvo);
  const RpeResult r_tum = Rpe({A, A * P_j}, {I, Q_j}, RpeConvention::kTumScript);
  ASSERT_EQ(r_evo.pairs.size(), 1u);
  EXPECT_NEAR(r_evo.trans_m.rmse, std::sqrt(2.0), kTol);
  EXPECT_NEAR(r_tum.trans_m.rmse, 2.0, kTol);
  EXPECT_NEAR(r_evo.rot_deg.rmse, 90.0, kTol);
  EXPECT_NEAR(r_tum.rot_deg.rmse, 90.0, kTol);
}

TEST(RelativePoseError, RotationOnlyErrorMovesTheTumTranslation) {
  // Q_rel = (I, (1,0,0)), P_rel = (Rz(90), (1,0,0)): evo E = (Rz(90), 0) -> 0 m;
  // tum E = (Rz(90), (1,0,0) - Rz(90)(1,0,0)) = (.., (1,-1,0)) -> sqrt(2) m.
  const Isometry3 I = Isometry3::Identity();
  const RpeResult evo = Rpe({I, Se3(RotZ(90.0), Vec3(1, 0, 0))}, {I, Trans(1, 0, 0)}, RpeConvention::kEvo);
  const RpeResult tum = Rpe({I, Se3(RotZ(90.0), Vec3(1, 0, 0))}, {I, Trans(1, 0, 0)}, RpeConvention::kTumScript);
  EXPECT_NEAR(evo.trans_m.rmse, 0.0, kTol);
  EXPECT_NEAR(tum.trans_m.rmse, std::sqrt(2.0), kTol);
  EXPECT_NEAR(evo.rot_deg.mean, 90.0, kTol);
}

// Ground truth with rotation and translation in every step: a circle, M = (Rz(10), (0.1, 0, 0)).
std::vector<Isometry3> Circle(int n, const Isometry3& step) {
  std::vector<Isometry3> T{Se3(RotX(20.0), Vec3(1, 2, 3))};
  for (int k = 1; k < n; ++k) T.push_back(T.back() * step);
  return T;
}
const Isometry3 kStep = Se3(RotZ(10.0), Vec3(0.1, 0, 0));

TEST(Rpe, PureWorldOffsetGivesZeroInBothConventions) {
  const std::vector<Isometry3> gt = Circle(20, kStep);
  std::vector<Isometry3> est;
  const Isometry3 offset = Se3(RotZ(33.0), Vec3(0.5, -1, 2));  // world translation + rotation
  for (const Isometry3& Q : gt) est.push_back(offset * Q);
  for (auto c : {RpeConvention::kEvo, RpeConvention::kTumScript}) {
    const RpeResult r = Rpe(est, gt, c, RpeDelta{5.0, false});
    EXPECT_EQ(r.pairs.size(), 15u);
    EXPECT_LT(r.trans_m.max, 1e-9);
    EXPECT_LT(r.rot_deg.max, 1e-6);
  }
}

TEST(Rpe, ConstantCameraRotationByHand) {
  // Ground truth translates 0.1 m along x per frame; the estimate's camera is turned by Rz(90)
  // (P_k = Q_k Rz(90)): P_rel = (I, Rz(-90)(0.1,0,0)) = (I, (0,-0.1,0)), so E = (I, (-0.1,-0.1,0))
  // in both conventions: 0.1 sqrt(2) m, 0 deg per frame.
  std::vector<Isometry3> gt, est;
  for (int k = 0; k < 10; ++k) {
    gt.push_back(Trans(0.1 * k, 0, 0));
    est.push_back(gt.back() * Se3(RotZ(90.0), Vec3::Zero()));
  }
  for (auto c : {RpeConvention::kEvo, RpeConvention::kTumScript}) {
    const RpeResult r = Rpe(est, gt, c);
    EXPECT_EQ(r.pairs.size(), 9u);
    EXPECT_NEAR(r.trans_m.rmse, 0.1 * std::sqrt(2.0), kTol);
    EXPECT_NEAR(r.trans_m.max, 0.1 * std::sqrt(2.0), kTol);
    EXPECT_NEAR(r.rot_deg.rmse, 0.0, kTol);
  }
}

TEST(Rpe, ConstantTranslationDriftPerStep) {
  // Orientation fixed (Rx(30)), ground truth steps (0.1,0,0), estimate steps (0.103,-0.004,0): a
  // world drift d = (0.003,-0.004,0), |d| = 0.005 per frame. Over Δ = 3 frames the error is
  // R^T 3d in both conventions: 0.015 m for every pair.
  std::vector<Isometry3> gt, est;
  for (int k = 0; k < 12; ++k) {
    gt.push_back(Se3(RotX(30.0), Vec3(0.1 * k, 0, 0)));
    est.push_back(Se3(RotX(30.0), Vec3(0.103 * k, -0.004 * k, 0)));
  }
  for (auto c : {RpeConvention::kEvo, RpeConvention::kTumScript}) {
    const RpeResult r = Rpe(est, gt, c, RpeDelta{3.0, false});
    EXPECT_EQ(r.pairs.size(), 9u);
    EXPECT_NEAR(r.trans_m.rmse, 0.015, kTol);
    EXPECT_NEAR(r.trans_m.mean, 0.015, kTol);
    EXPECT_NEAR(r.trans_m.median, 0.015, kTol);
    EXPECT_NEAR(r.trans_m.max, 0.015, kTol);
    EXPECT_NEAR(r.rot_deg.rmse, 0.0, kTol);
  }
}

TEST(Rpe, BodyFrameDriftOnACircleEqualsTheDriftInEvo) {
  // P_k = (M D)^k with D = (I, (0.01, 0.02, 0)): evo E = M^-1 M D = D -> |t_D| = sqrt(0.0005).
  // tum E = M D M^-1 = (I, R_M t_D) -> the same length.
  const Isometry3 D = Trans(0.01, 0.02, 0.0);
  const std::vector<Isometry3> gt = Circle(15, kStep), est = Circle(15, kStep * D);
  for (auto c : {RpeConvention::kEvo, RpeConvention::kTumScript}) {
    const RpeResult r = Rpe(est, gt, c);
    EXPECT_NEAR(r.trans_m.rmse, std::sqrt(0.0005), kTol);
    EXPECT_NEAR(r.trans_m.max, std::sqrt(0.0005), kTol);
    EXPECT_NEAR(r.rot_deg.rmse, 0.0, kTol);
  }
}

TEST(Rpe, RotationalDriftOnACircleDiffersBetweenConventions) {
  // D = (Rz(1), 0): evo E = D -> 0 m, 1 deg. tum E = M D M^-1 = (Rz(1), (I - Rz(1)) t_M) ->
  // |t| = 0.1 * 2 sin(0.5 deg) = 0.00174531 m, 1 deg.
  const Isometry3 D = Se3(RotZ(1.0), Vec3::Zero());
  const std::vector<Isometry3> gt = Circle(15, kStep), est = Circle(15, kStep * D);
  const RpeResult evo = Rpe(est, gt, RpeConvention::kEvo);
  const RpeResult tum = Rpe(est, gt, RpeConvention::kTumScript);
  EXPECT_NEAR(evo.trans_m.rmse, 0.0, 1e-9);
  EXPECT_NEAR(tum.trans_m.rmse, 0.2 * std::sin(Deg(0.5)), 1e-9);
  EXPECT_NEAR(tum.trans_m.rmse, 0.00174531, 1e-8);
  EXPECT_NEAR(evo.rot_deg.rmse, 1.0, 1e-9);
  EXPECT_NEAR(tum.rot_deg.mean, 1.0, 1e-9);
}

std::vector<double> Clock(int n, double dt = 1.0 / 30.0) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(50.0 + k * dt);
  return t;
}

TEST(RpePairs, SecondsMatchFramesOnARegularClock) {
  const std::vector<double> t = Clock(91);  // 3 s at 30 Hz
  const double tol = HalfMedianInterval(t);
  EXPECT_NEAR(tol, 1.0 / 60.0, 1e-9);
  const auto frames = RpePairIndices(t, ParseRpeDelta("30f"), tol);
  const auto seconds = RpePairIndices(t, ParseRpeDelta("1s"), tol);
  EXPECT_EQ(frames.size(), 61u);
  EXPECT_EQ(frames, seconds);
  EXPECT_EQ(RpePairIndices(t, ParseRpeDelta("0.5s"), tol).size(), 76u);  // j = i + 15
  EXPECT_EQ(RpePairIndices(t, ParseRpeDelta("0.5s"), tol)[0], std::make_pair(0, 15));
}

TEST(RpePairs, SecondsSkipTargetsThatFallIntoAGap) {
  // Remove frames 40..44. Frames: j = i + 30 over the 86 left -> 56 pairs. Seconds: i in 0..60
  // except 40..44 (gone) and 10..14 (t_i + 1 s falls into the gap, nearest stamp 1/30 s away).
  std::vector<double> t;
  for (int k = 0; k < 91; ++k) {
    if (k < 40 || k > 44) t.push_back(50.0 + k / 30.0);
  }
  const double tol = 1.0 / 60.0;
  EXPECT_EQ(RpePairIndices(t, ParseRpeDelta("30f"), tol).size(), 56u);
  const auto seconds = RpePairIndices(t, ParseRpeDelta("1s"), tol);
  EXPECT_EQ(seconds.size(), 51u);
  for (const auto& [i, j] : seconds) EXPECT_NEAR(t[j] - t[i], 1.0, 1e-9);
}

TEST(RpePairs, SecondsTolerateJitterAndStopAtTheEnd) {
  std::vector<double> t = Clock(61);  // 2 s
  for (size_t k = 0; k < t.size(); ++k) t[k] += (k % 3 == 0 ? 0.004 : -0.003);
  const auto pairs = RpePairIndices(t, ParseRpeDelta("1s"), HalfMedianInterval(t));
  EXPECT_EQ(pairs.size(), 31u);
  for (const auto& [i, j] : pairs) EXPECT_EQ(j, i + 30);
  EXPECT_TRUE(RpePairIndices(t, ParseRpeDelta("3s"), 1.0 / 60).empty());
}

TEST(Rpe, MismatchedListsAreRejected) {
  EXPECT_THROW(ComputeRpe(OnClock({Trans(0, 0, 0)}), {}, kOneFrame, RpeConvention::kEvo), InvalidInput);
}

}  // namespace
}  // namespace mmvo
