// Shared by the CME tests: synthetic point and line correspondences seen at a known pose (the TUM
// fr1 camera with distortion), and the error of an estimate against that pose.
#pragma once

#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <vector>

#include "common/test_support.h"
#include "mmvo/estimation/cme.h"

namespace mmvo::cme_test {

inline const Isometry3 kTruth =
    MakeIsometry(Quat(Eigen::AngleAxisd(0.1, Vec3(0.3, 1.0, -0.2).normalized())), Vec3(0.06, -0.03, 0.1));

struct Scene {
  CmeInput input;
  std::vector<bool> point_outlier, line_outlier;
};

// `n_points` points and `n_lines` segments seen from the source camera and, at kTruth, from the
// target camera, with Gaussian pixel noise. The current segment is a randomly cut piece of the
// projected segment (detectors cut lines differently in each frame). Outliers get random pixels.
inline Scene MakeScene(const PinholeCamera& cam, int n_points, int n_lines, double outlier_share, double noise_px,
                       uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 5.0), u01(0.0, 1.0), upx(10, 630), upy(10, 470);
  std::uniform_real_distribution<double> cut_a(-0.15, 0.15), cut_b(0.85, 1.15), len(0.4, 1.2);
  std::normal_distribution<double> noise(0.0, noise_px);
  Scene s;
  while (static_cast<int>(s.input.points_source.size()) < n_points) {
    const double z = uz(rng);  // one draw per statement, z first: the same scene with every compiler
    const double y = 0.8 * ux(rng);
    const Vec3 X(ux(rng), y, z);
    Vec2 px;
    if (!cam.Project(kTruth * X, &px) || !cam.InImage(px, 5)) continue;
    const bool out = u01(rng) < outlier_share;
    s.input.points_source.push_back(X);
    Vec2 pixel;
    if (out) {
      const double v = upy(rng);
      pixel = Vec2(upx(rng), v);
    } else {
      const double nv = noise(rng);
      pixel = px + Vec2(noise(rng), nv);
    }
    s.input.pixels_target.push_back(pixel);
    s.point_outlier.push_back(out);
  }
  while (static_cast<int>(s.input.lines.size()) < n_lines) {
    const double pz = uz(rng);
    const double py = 0.8 * ux(rng);
    const Vec3 P(ux(rng), py, pz);
    const double dz = 0.5 * ux(rng);
    const double dy = ux(rng);
    const Vec3 dir = Vec3(ux(rng), dy, dz).normalized();
    const Vec3 Q = P + len(rng) * dir;
    LineCorrespondence c;
    c.start_source = P;
    c.end_source = Q;
    const Vec3 A = P + cut_a(rng) * (Q - P), B = P + cut_b(rng) * (Q - P);
    if (!cam.Project(kTruth * A, &c.start_px) || !cam.Project(kTruth * B, &c.end_px)) continue;
    if (!cam.InImage(c.start_px, 5) || !cam.InImage(c.end_px, 5)) continue;
    if ((c.start_px - c.end_px).norm() < 40.0) continue;
    const bool out = u01(rng) < outlier_share;
    if (out) {
      do {
        const double sv = upy(rng);
        c.start_px = Vec2(upx(rng), sv);
        const double ev = upy(rng);
        c.end_px = Vec2(upx(rng), ev);
      } while ((c.start_px - c.end_px).norm() < 40.0);
    } else {
      const double sv = noise(rng);
      c.start_px += Vec2(noise(rng), sv);
      const double ev = noise(rng);
      c.end_px += Vec2(noise(rng), ev);
    }
    s.input.lines.push_back(c);
    s.line_outlier.push_back(out);
  }
  return s;
}

// kTruth perturbed by `deg` degrees and `m` metres in fixed, non-axis-aligned directions.
inline Isometry3 Perturbed(double deg, double m) {
  return MakeIsometry(Quat(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3(0.5, -0.7, 0.4).normalized())),
                      m * Vec3(-0.6, 0.3, 0.74).normalized()) *
         kTruth;
}

inline double RotErrDeg(const Isometry3& T) { return RotationAngle(kTruth.inverse() * T) * 180.0 / M_PI; }
inline double TransErrM(const Isometry3& T) { return (kTruth.inverse() * T).translation().norm(); }

struct Outcome {
  bool ok = false;
  CmeReport report;
  double rot_deg = 0.0, trans_m = 0.0;
};

inline Outcome Refine(const CmeOptions& o, const CmeInput& in, const Isometry3& start) {
  const PinholeCamera cam(test::TumFr1Camera());
  Outcome out;
  Isometry3 T = start;
  out.ok = RefinePoseCme(o, in, cam, &T, &out.report);
  out.rot_deg = RotErrDeg(T);
  out.trans_m = TransErrM(T);
  std::cout << "  rot " << out.rot_deg << " deg, trans " << out.trans_m * 1000 << " mm, iters " << out.report.iterations
            << ", cost " << out.report.initial_cost << " -> " << out.report.final_cost << ", inliers "
            << out.report.num_inlier_points << "p/" << out.report.num_inlier_lines << "l, rmse "
            << out.report.point_rmse_px << "/" << out.report.line_rmse_px << " px\n";
  return out;
}

inline CmeInput PointsOnly(CmeInput in) {
  in.lines.clear();
  return in;
}
inline CmeInput LinesOnly(CmeInput in) {
  in.points_source.clear();
  in.pixels_target.clear();
  return in;
}

}  // namespace mmvo::cme_test
