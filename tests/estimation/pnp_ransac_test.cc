#include "mmvo/estimation/pnp_ransac.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

struct Problem {
  std::vector<Vec3> points;
  std::vector<Vec2> pixels;
  std::vector<bool> outlier;
  Isometry3 T_target_source;
};

// Points in front of the source camera, observed by a target camera at a known pose, with pixel
// noise and a share of gross outliers.
Problem MakeProblem(const PinholeCamera& cam, int n, double outlier_share, double noise_px, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 5.0), upx(0, 640), upy(0, 480);
  std::normal_distribution<double> noise(0.0, noise_px);
  Problem p;
  p.T_target_source =
      MakeIsometry(Quat(Eigen::AngleAxisd(0.12, Vec3(0.3, 1.0, -0.2).normalized())), Vec3(0.08, -0.05, 0.12));
  while (static_cast<int>(p.points.size()) < n) {
    const double z = uz(rng);  // one draw per statement, z first: the same scene with every compiler
    const double y = ux(rng) * 0.8;
    const Vec3 X(ux(rng), y, z);
    Vec2 px;
    if (!cam.Project(p.T_target_source * X, &px) || !cam.InImage(px, 5)) continue;
    const bool out = std::uniform_real_distribution<double>(0, 1)(rng) < outlier_share;
    p.points.push_back(X);
    Vec2 pixel;
    if (out) {
      const double v = upy(rng);
      pixel = Vec2(upx(rng), v);
    } else {
      const double nv = noise(rng);
      pixel = px + Vec2(noise(rng), nv);
    }
    p.pixels.push_back(pixel);
    p.outlier.push_back(out);
  }
  return p;
}

TEST(PnpRansac, RecoversPoseWithHalfOutliers) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Problem p = MakeProblem(cam, 300, 0.5, 0.5, 3);
  PnpRansacOptions o;
  Isometry3 T;
  PnpReport report;
  ASSERT_TRUE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, Isometry3::Identity(), &T, &report)) << report.failure;
  const Isometry3 E = p.T_target_source.inverse() * T;
  EXPECT_LT(E.translation().norm(), 0.005);         // 5 mm
  EXPECT_LT(RotationAngle(E) * 180.0 / M_PI, 0.1);  // 0.1 degree
  int true_inliers = 0, wrong = 0;
  for (int i : report.inliers) (p.outlier[i] ? wrong : true_inliers)++;
  const int total_inliers = static_cast<int>(std::count(p.outlier.begin(), p.outlier.end(), false));
  EXPECT_GE(true_inliers, 0.95 * total_inliers);
  EXPECT_LE(wrong, 3);  // a random outlier can land within 3 px by chance
  EXPECT_LT(report.inlier_rmse_px, 1.0);
}

// The refinement minimises the inliers' squared reprojection error: OpenCV's Levenberg-Marquardt
// (cv::solvePnPRefineLM, the same cost), started at the result on the same inliers, finds no
// lower cost and stays put.
TEST(PnpRansac, RefinedPoseIsTheLeastSquaresPoseOfItsInliers) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Problem p = MakeProblem(cam, 300, 0.3, 0.7, 21);
  PnpRansacOptions o;
  o.refine_iterations = 1;
  Isometry3 T;
  PnpReport report;
  ASSERT_TRUE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, Isometry3::Identity(), &T, &report)) << report.failure;
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (const int i : report.inliers) {
    obj.emplace_back(p.points[i].x(), p.points[i].y(), p.points[i].z());
    const Vec2 u = cam.Undistort(p.pixels[i]);
    img.emplace_back((u.x() - cam.options().cx) / cam.options().fx, (u.y() - cam.options().cy) / cam.options().fy);
  }
  const auto cost = [&](const Isometry3& pose) {
    double c = 0.0;
    for (size_t k = 0; k < obj.size(); ++k) {
      const Vec3 q = pose * Vec3(obj[k].x, obj[k].y, obj[k].z);
      c += std::pow(q.x() / q.z() - img[k].x, 2) + std::pow(q.y() / q.z() - img[k].y, 2);
    }
    return c;
  };
  cv::Mat R, rvec, tvec;
  cv::eigen2cv(Mat3(T.linear()), R);
  cv::Rodrigues(R, rvec);
  tvec = (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
  cv::solvePnPRefineLM(obj, img, cv::Matx33d::eye(), cv::noArray(), rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-12));
  cv::Rodrigues(rvec, R);
  Mat3 Re;
  cv::cv2eigen(R, Re);
  Isometry3 T_cv = Isometry3::Identity();
  T_cv.linear() = Re;
  T_cv.translation() = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  EXPECT_LE(cost(T), cost(T_cv) * (1.0 + 1e-9));
  EXPECT_LT((T.inverse() * T_cv).translation().norm(), 1e-7);
  EXPECT_LT(RotationAngle(T.inverse() * T_cv), 1e-7);
}

TEST(PnpRansac, DeterministicForASeed) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Problem p = MakeProblem(cam, 200, 0.4, 0.5, 11);
  PnpRansacOptions o;
  o.use_prior_hypothesis = false;
  Isometry3 T1, T2;
  PnpReport r1, r2;
  ASSERT_TRUE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, Isometry3::Identity(), &T1, &r1));
  ASSERT_TRUE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, Isometry3::Identity(), &T2, &r2));
  EXPECT_TRUE(T1.isApprox(T2, 1e-12));
  EXPECT_EQ(r1.inliers, r2.inliers);
}

TEST(PnpRansac, GoodPriorIsUsed) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Problem p = MakeProblem(cam, 200, 0.3, 0.3, 5);
  PnpRansacOptions o;
  Isometry3 T;
  PnpReport report;
  ASSERT_TRUE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, p.T_target_source, &T, &report));
  EXPECT_LT((p.T_target_source.inverse() * T).translation().norm(), 0.005);
}

TEST(PnpRansac, FailsWithoutConsensus) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Problem p = MakeProblem(cam, 100, 1.0, 0.0, 9);  // all outliers
  PnpRansacOptions o;
  Isometry3 T;
  PnpReport report;
  EXPECT_FALSE(EstimatePosePnpRansac(o, p.points, p.pixels, cam, Isometry3::Identity(), &T, &report));
  EXPECT_NE(report.failure.find("no consensus"), std::string::npos) << report.failure;
}

TEST(PnpRansac, TooFewCorrespondences) {
  const PinholeCamera cam(test::TumFr1Camera());
  Isometry3 T;
  PnpReport report;
  EXPECT_FALSE(EstimatePosePnpRansac({}, {Vec3(0, 0, 1)}, {Vec2(300, 200)}, cam, Isometry3::Identity(), &T, &report));
  EXPECT_EQ(report.num_correspondences, 1);
  EXPECT_THROW(EstimatePosePnpRansac({}, {Vec3(0, 0, 1)}, {}, cam, Isometry3::Identity(), &T, &report), InvalidInput);
}

TEST(PnpRansac, OptionsValidateNameTheKey) {
  PnpRansacOptions o;
  o.max_reprojection_px = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.pnp.max_reprojection_px: must be > 0"), std::string::npos)
        << e.what();
  }
}

// FEF²'s `selection: sampling`: hypotheses come from the best-ranked prefix only. With 80 %
// outliers, but the first 60 correspondences all inliers, a sample from the prefix is always
// clean, so RANSAC stops after a handful of hypotheses; without the prefix it needs hundreds.
TEST(PnpRansac, SampleFirstDrawsHypothesesFromTheRankedPrefix) {
  const PinholeCamera cam(test::TumFr1Camera());
  Problem clean = MakeProblem(cam, 60, 0.0, 0.5, 5);
  const Problem dirty = MakeProblem(cam, 300, 0.95, 0.5, 6);
  for (size_t i = 0; i < dirty.points.size(); ++i) {
    clean.points.push_back(dirty.points[i]);
    clean.pixels.push_back(dirty.pixels[i]);
  }
  PnpRansacOptions o;
  o.use_prior_hypothesis = false;
  o.max_iterations = 2000;
  Isometry3 T;
  PnpReport ranked, uniform;
  o.sample_first = 60;
  ASSERT_TRUE(EstimatePosePnpRansac(o, clean.points, clean.pixels, cam, Isometry3::Identity(), &T, &ranked))
      << ranked.failure;
  const Isometry3 E = clean.T_target_source.inverse() * T;
  EXPECT_LT(E.translation().norm(), 0.01);
  EXPECT_GE(ranked.num_inliers, 60);  // consensus still counts every correspondence
  o.sample_first = 0;
  EstimatePosePnpRansac(o, clean.points, clean.pixels, cam, Isometry3::Identity(), &T, &uniform);
  std::printf("iterations: ranked prefix %d, uniform %d\n", ranked.iterations, uniform.iterations);
  EXPECT_LT(ranked.iterations, 30);
  EXPECT_GT(uniform.iterations, 5 * ranked.iterations);
}

}  // namespace
}  // namespace mmvo
