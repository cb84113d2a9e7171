#include "mmvo/eval/umeyama.h"

#include <gtest/gtest.h>

#include <random>

#include "eval/eval_test_util.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

std::vector<Vec3> RandomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3> p;
  for (int k = 0; k < n; ++k) {
    const double z = u(rng);  // one draw per statement: the same points with every compiler
    const double y = u(rng);
    p.emplace_back(u(rng), y, z);
  }
  return p;
}

TEST(Umeyama, RecoversAKnownSimilarity) {
  const std::vector<Vec3> src = RandomPoints(12, 1);
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vec3 t(0.3, -1.2, 2.0);
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.push_back(2.5 * R * p + t);
  const UmeyamaResult fit = UmeyamaAlignment(src, dst, true);
  EXPECT_FALSE(fit.scale_degenerate);
  EXPECT_NEAR(fit.T_dst_src.scale, 2.5, 1e-9);
  EXPECT_LT((fit.T_dst_src.R - R).norm(), 1e-9);
  EXPECT_LT((fit.T_dst_src.t - t).norm(), 1e-9);
}

TEST(Umeyama, WithoutScaleRecoversARigidMotion) {
  const std::vector<Vec3> src = RandomPoints(8, 2);
  const Mat3 R = test::RotZ(120.0) * test::RotX(-35.0);
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.push_back(R * p + Vec3(5, 6, 7));
  const UmeyamaResult fit = UmeyamaAlignment(src, dst, false);
  EXPECT_DOUBLE_EQ(fit.T_dst_src.scale, 1.0);
  EXPECT_LT((fit.T_dst_src.R - R).norm(), 1e-9);
  EXPECT_LT((fit.T_dst_src.t - Vec3(5, 6, 7)).norm(), 1e-9);
}

TEST(Umeyama, NeverReturnsAReflection) {
  // dst is the mirror image of src (z -> -z): the best proper rotation, not the mirror, is
  // returned.
  const std::vector<Vec3> src = RandomPoints(10, 3);
  std::vector<Vec3> dst;
  for (const Vec3& p : src) dst.emplace_back(p.x(), p.y(), -p.z());
  const UmeyamaResult fit = UmeyamaAlignment(src, dst, false);
  EXPECT_NEAR(fit.T_dst_src.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((fit.T_dst_src.R * fit.T_dst_src.R.transpose() - Mat3::Identity()).norm(), 1e-12);
}

TEST(Umeyama, SinglePointIsDegenerateForScaleButMapsThePoint) {
  const UmeyamaResult fit = UmeyamaAlignment({Vec3(1, 2, 3)}, {Vec3(4, 4, 4)}, true);
  EXPECT_TRUE(fit.scale_degenerate);
  EXPECT_DOUBLE_EQ(fit.T_dst_src.scale, 1.0);
  EXPECT_LT((fit.T_dst_src * Vec3(1, 2, 3) - Vec3(4, 4, 4)).norm(), 1e-12);
}

TEST(Umeyama, MismatchedSizesAreRejected) {
  try {
    UmeyamaAlignment({Vec3::Zero(), Vec3::Ones()}, {Vec3::Zero()}, false);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("got 2 and 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(UmeyamaAlignment({}, {}, false), InvalidInput);
}

TEST(Similarity3, ApplyRotatesOrientationAndMapsPosition) {
  Similarity3 S;
  S.R = test::RotZ(90.0);
  S.t = Vec3(1, 0, 0);
  S.scale = 2.0;
  const Isometry3 T = S.Apply(test::Se3(test::RotX(10.0), Vec3(1, 0, 0)));
  EXPECT_LT((T.translation() - Vec3(1, 2, 0)).norm(), 1e-12);
  EXPECT_LT((T.linear() - test::RotZ(90.0) * test::RotX(10.0)).norm(), 1e-12);
}

}  // namespace
}  // namespace mmvo
