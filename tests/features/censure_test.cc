// CenSurE repeatability (Agrawal et al. 2008, §5): the fraction of keypoints of view A whose mapped
// location in view B has a keypoint of B within 2.5 px and of similar scale, under rotations and
// scale changes of the textured plane (known homography) and between two rendered views of the
// synthetic room (mapped through the depth and the poses). ORB's numbers are printed alongside.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "features/synthetic_views.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/matcher.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

constexpr double kMaxDistancePx = 2.5;
constexpr double kMaxScaleRatio = 1.5;  // sizes "similar": within a factor 1.5 of the mapped size
constexpr int kBorderPx = 30;           // A keypoints must map this far inside B (warp borders)

// Where a view-A point lands in view B, and the local scale change (B size / A size).
struct Mapped {
  cv::Point2d pt;
  double scale = 1.0;
};
using Mapping = std::function<std::optional<Mapped>(const cv::Point2f&)>;

struct Repeatability {
  int considered = 0, repeated = 0;
  double Rate() const { return considered ? static_cast<double>(repeated) / considered : 0.0; }
};

Repeatability Measure(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b, const Mapping& map,
                      const cv::Size& size) {
  Repeatability r;
  for (const cv::KeyPoint& ka : a) {
    const auto m = map(ka.pt);
    if (!m || m->pt.x < kBorderPx || m->pt.y < kBorderPx || m->pt.x >= size.width - kBorderPx ||
        m->pt.y >= size.height - kBorderPx) {
      continue;
    }
    ++r.considered;
    for (const cv::KeyPoint& kb : b) {
      const double d = std::hypot(kb.pt.x - m->pt.x, kb.pt.y - m->pt.y);
      const double ratio = kb.size / (ka.size * m->scale);
      if (d <= kMaxDistancePx && ratio <= kMaxScaleRatio && ratio >= 1.0 / kMaxScaleRatio) {
        ++r.repeated;
        break;
      }
    }
  }
  return r;
}

std::vector<cv::KeyPoint> Detect(const std::string& detector, const cv::Mat& gray) {
  FeatureOptions o;
  o.detectors = {detector};
  return FeatureExtractor(o).Extract(gray).points.at(0).keypoints;
}

Repeatability UnderHomography(const std::string& detector, double angle_deg, double scale) {
  const test::ViewPair v = test::MakeViewPair(test::TestHomography(angle_deg, scale, {0, 0}));
  const Mapping map = [&](const cv::Point2f& p) -> std::optional<Mapped> {
    return Mapped{test::Apply(v.H_second_first, p), scale};
  };
  return Measure(Detect(detector, v.first), Detect(detector, v.second), map, v.second.size());
}

struct Case {
  const char* name;
  double angle_deg, scale;
  double min_censure;  // asserted bound, from the measurements below
};

TEST(CensureRepeatability, RotationsAndScaleChangesOfATexturedPlane) {
  // Measured censure (orb): rotation 15° 0.822 (0.850), 30° 0.781 (0.840), 45° 0.808 (0.824);
  // scale 0.7 0.601 (0.770), 0.85 0.705 (0.846), 1.2 0.781 (0.835), 1.4 0.768 (0.788). Scale 0.7 is
  // the weakest because the smallest blobs (n = 2) of A shrink below the smallest extremum scale.
  // The bounds leave ~0.15 below the measurements.
  const std::vector<Case> cases{{"rotation 15 deg", 15, 1.0, 0.65}, {"rotation 30 deg", 30, 1.0, 0.6},
                                {"rotation 45 deg", 45, 1.0, 0.65}, {"scale 0.7", 0, 0.7, 0.4},
                                {"scale 0.85", 0, 0.85, 0.55},      {"scale 1.2", 0, 1.2, 0.6},
                                {"scale 1.4", 0, 1.4, 0.6}};
  for (const Case& c : cases) {
    const Repeatability censure = UnderHomography("censure", c.angle_deg, c.scale);
    const Repeatability orb = UnderHomography("orb", c.angle_deg, c.scale);
    std::printf("%-16s censure %.3f (%d of %d)   orb %.3f (%d of %d)\n", c.name, censure.Rate(), censure.repeated,
                censure.considered, orb.Rate(), orb.repeated, orb.considered);
    EXPECT_GE(censure.considered, 150) << c.name;
    EXPECT_GE(censure.Rate(), c.min_censure) << c.name;
  }
}

TEST(CensureMatching, RbriefPrecisionUnderRotationAndScale) {
  // The octave chosen from the blob size (descriptor_patch_ratio) is what makes rBRIEF work across
  // scale changes. Measured (matches, precision) censure / orb: 30°: 304 / 0.984, 295 / 0.936;
  // 10° x 1.2: 201 / 0.955, 261 / 0.908; 10° x 0.7: 141 / 0.936, 205 / 0.976.
  for (const auto& [angle, scale] : std::vector<std::pair<double, double>>{{30, 1.0}, {10, 1.2}, {10, 0.7}}) {
    const test::ViewPair v = test::MakeViewPair(test::TestHomography(angle, scale, {0, 0}));
    for (const char* detector : {"censure", "orb"}) {
      FeatureOptions o;
      o.detectors = {detector};
      FeatureExtractor extractor(o);
      const PointFeatures a = extractor.Extract(v.first).points[0], b = extractor.Extract(v.second).points[0];
      auto matcher = CreateMatcher(MatcherOptions{});
      matcher->SetSource(a.descriptors);
      const auto matches = matcher->Match(b.descriptors);
      const int correct = test::CountCorrect(matches, a.keypoints, b.keypoints, v.H_second_first);
      const double precision = matches.empty() ? 0.0 : static_cast<double>(correct) / matches.size();
      std::printf("%-7s rotation %2.0f deg scale %.1f: %zu matches, precision %.3f\n", detector, angle, scale,
                  matches.size(), precision);
      if (std::string(detector) == "censure") {
        EXPECT_GE(precision, 0.85) << angle << " " << scale;
        EXPECT_GE(matches.size(), 100u) << angle << " " << scale;
      }
    }
  }
}

TEST(CensureRepeatability, TwoRenderedViewsOfTheSyntheticRoom) {
  SyntheticOptions options;
  options.frames = 16;
  SyntheticSequence sequence(options);
  RgbdFrame a, b;
  sequence.RenderFrame(0, &a);
  sequence.RenderFrame(15, &b);  // 0.5 s later along the hand-held path
  const PinholeCamera& camera = sequence.camera();
  const Isometry3 T_b_a =
      sequence.trajectory().Pose(b.timestamp_s).inverse() * sequence.trajectory().Pose(a.timestamp_s);
  const Mapping map = [&](const cv::Point2f& p) -> std::optional<Mapped> {
    const double z_a = a.DepthAt(cvRound(p.x), cvRound(p.y));
    if (z_a <= 0) return std::nullopt;
    const Vec3 p_b = T_b_a * camera.BackProject(Vec2(p.x, p.y), z_a);
    Vec2 px;
    if (!camera.Project(p_b, &px) || !camera.InImage(px)) return std::nullopt;
    // Occluded in B: the surface B sees there is nearer than the point.
    const double z_seen = b.DepthAt(cvRound(px.x()), cvRound(px.y()));
    if (z_seen <= 0 || std::abs(z_seen - p_b.z()) > 0.03 * p_b.z() + 0.01) return std::nullopt;
    return Mapped{{px.x(), px.y()}, z_a / p_b.z()};
  };
  cv::Mat gray_a, gray_b;
  cv::cvtColor(a.color, gray_a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.color, gray_b, cv::COLOR_BGR2GRAY);
  const Repeatability censure = Measure(Detect("censure", gray_a), Detect("censure", gray_b), map, gray_b.size());
  const Repeatability orb = Measure(Detect("orb", gray_a), Detect("orb", gray_b), map, gray_b.size());
  std::printf("rendered room, frames 0 -> 15: censure %.3f (%d of %d)   orb %.3f (%d of %d)\n", censure.Rate(),
              censure.repeated, censure.considered, orb.Rate(), orb.repeated, orb.considered);
  // Measured: censure 0.818 (310 of 379), orb 0.862 (268 of 311).
  EXPECT_GE(censure.considered, 200);
  EXPECT_GE(censure.Rate(), 0.65);
}

}  // namespace
}  // namespace mmvo
