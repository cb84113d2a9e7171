// The point detectors (orb, gftt, censure) through FeatureExtractor: counts, keypoint fields,
// rBRIEF matching precision on the synthetic view pair, the shared pyramid, concurrency.
#include <gtest/gtest.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "features/censure_filters.h"
#include "features/corner_response.h"
#include "features/synthetic_views.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/matcher.h"

namespace mmvo {
namespace {

FeatureOptions Only(const std::string& detector) {
  FeatureOptions o;
  o.detectors = {detector};
  return o;
}

class EachDetector : public ::testing::TestWithParam<std::string> {};

TEST_P(EachDetector, FindsManyDescribableKeypoints) {
  FeatureExtractor extractor(Only(GetParam()));
  const cv::Mat gray = test::MakeTexturedImage();
  const FrameFeatures f = extractor.Extract(gray);
  ASSERT_EQ(f.points.size(), 1u);
  const PointFeatures& p = f.points[0];
  EXPECT_EQ(p.detector, GetParam());
  const int n = static_cast<int>(p.keypoints.size());
  std::printf("%s: %d keypoints\n", GetParam().c_str(), n);
  // Measured: 500 for each (the budget) on this view.
  EXPECT_GE(n, 300);
  EXPECT_LE(n, 500);
  ASSERT_EQ(p.descriptors.rows, n);
  const FrameImages images(gray, 1.2, 8);
  std::set<int> octaves;
  for (const cv::KeyPoint& k : p.keypoints) {
    EXPECT_GE(k.angle, 0.f);
    EXPECT_LT(k.angle, 360.f);
    EXPECT_GT(k.size, 0.f);
    EXPECT_GT(k.response, 0.f);
    EXPECT_TRUE(images.InsideLevel(k.pt, k.octave, 19)) << k.pt << " octave " << k.octave;
    octaves.insert(k.octave);
  }
  if (GetParam() == "gftt") {
    EXPECT_EQ(octaves, std::set<int>{0});
    EXPECT_FLOAT_EQ(p.keypoints[0].size, 31.f);  // gftt.size_px until FEF² sets it
  } else {
    EXPECT_GE(octaves.size(), 3u);  // multi-scale
  }
}

TEST_P(EachDetector, RbriefMatchesTheWarpedViewPrecisely) {
  const test::ViewPair views = test::MakeViewPair();
  FeatureExtractor extractor(Only(GetParam()));
  const PointFeatures a = extractor.Extract(views.first).points[0];
  const PointFeatures b = extractor.Extract(views.second).points[0];
  auto matcher = CreateMatcher(MatcherOptions{});
  matcher->SetSource(a.descriptors);
  const auto matches = matcher->Match(b.descriptors);
  const int correct = test::CountCorrect(matches, a.keypoints, b.keypoints, views.H_second_first);
  const double precision = matches.empty() ? 0.0 : static_cast<double>(correct) / matches.size();
  std::printf("%s: %zu matches, %d correct (3 px), precision %.3f\n", GetParam().c_str(), matches.size(), correct,
              precision);
  // Measured: orb 287 of 294 (0.976), gftt 347 of 347 (1.000), censure 312 of 316 (0.987).
  EXPECT_GE(precision, 0.93);
  EXPECT_GE(correct, 240);
}

INSTANTIATE_TEST_SUITE_P(Detectors, EachDetector, ::testing::Values("orb", "gftt", "censure"),
                         [](const auto& info) { return info.param; });

TEST(Gftt, ResponseIsTheMinimumEigenvalue) {
  const cv::Mat gray = test::MakeTexturedImage();
  auto gftt = CreateDetector("gftt", FeatureOptions{});
  EXPECT_EQ(gftt->MaxFeatures(), 500);
  std::vector<cv::KeyPoint> kps;
  gftt->Detect(FrameImages(gray, 1.2, 8), 200, &kps);
  ASSERT_EQ(kps.size(), 200u);
  cv::Mat eig;
  cv::cornerMinEigenVal(gray, eig, 3, 3);
  double best = 0.0;
  cv::minMaxLoc(eig, nullptr, &best);
  for (size_t i = 0; i < kps.size(); ++i) {
    const cv::KeyPoint& k = kps[i];
    // The detector's own response computation agrees with OpenCV's to float rounding.
    EXPECT_NEAR(k.response, eig.at<float>(cvRound(k.pt.y), cvRound(k.pt.x)), 1e-5 * best) << i;
    EXPECT_EQ(k.angle, -1.f);  // orientation is the extractor's job
    if (i > 0) {
      EXPECT_LE(k.response, kps[i - 1].response);
    }
    for (size_t j = 0; j < i; ++j) EXPECT_GE(cv::norm(k.pt - kps[j].pt), 8.0 - 1e-3);  // min_distance_px
  }
}

// The largest |ours - cv::cornerMinEigenVal| over the image, relative to OpenCV's best response.
double MinEigenDifference(const cv::Mat& gray) {
  cv::Mat ours, theirs;
  internal::MinEigenResponse3x3(gray, &ours);
  // A region of a larger image is an image of its own to ours; OpenCV's filters would read the
  // pixels around the region, so OpenCV gets a copy.
  cv::cornerMinEigenVal(gray.clone(), theirs, 3, 3);
  EXPECT_EQ(ours.type(), CV_32F);
  EXPECT_EQ(ours.size(), gray.size());
  if (ours.size() != gray.size() || ours.type() != CV_32F) return 1.0;
  double best = 0.0, diff = 0.0;
  cv::minMaxLoc(cv::abs(theirs), nullptr, &best);
  cv::minMaxLoc(cv::abs(ours - theirs), nullptr, &diff);
  return best > 0.0 ? diff / best : diff;
}

TEST(Gftt, OwnResponseEqualsOpenCvsAtEveryPixelAndBorder) {
  // Textured, pure noise, every small size (the reflect-101 borders of rows and columns, the SIMD
  // loop's tail), a region of a larger image (row stride), a flat image.
  EXPECT_LT(MinEigenDifference(test::MakeTexturedImage()), 1e-5);
  cv::RNG rng(7);
  cv::Mat noise(97, 131, CV_8UC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  EXPECT_LT(MinEigenDifference(noise), 1e-5);
  for (int rows = 1; rows <= 9; ++rows) {
    for (int cols = 1; cols <= 11; ++cols) {
      EXPECT_LT(MinEigenDifference(noise(cv::Rect(3, 5, cols, rows))), 1e-5) << rows << " x " << cols;
    }
  }
  EXPECT_LT(MinEigenDifference(noise(cv::Rect(10, 20, 64, 40))), 1e-5);
  cv::Mat flat(20, 30, CV_8UC1, cv::Scalar(77)), response;
  internal::MinEigenResponse3x3(flat, &response);
  EXPECT_EQ(cv::countNonZero(response), 0);
  EXPECT_THROW(internal::MinEigenResponse3x3(cv::Mat(8, 8, CV_32F, cv::Scalar(0)), &response), InvalidInput);
  EXPECT_THROW(internal::MinEigenResponse3x3(cv::Mat(), &response), InvalidInput);
}

TEST(Rbrief, SharedPyramidGivesCvOrbsDescriptors) {
  // ORB keypoints described level by level on the shared pyramid equal cv::ORB::compute on the
  // whole image (which builds its own pyramid), except where cv::ORB's border rule differs.
  const cv::Mat gray = test::MakeTexturedImage();
  FeatureExtractor extractor{FeatureOptions{}};
  const PointFeatures ours = extractor.Extract(gray).points[0];
  std::vector<cv::KeyPoint> kps = ours.keypoints;
  cv::Mat theirs;
  cv::ORB::create(500, 1.2f, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20)->compute(gray, kps, theirs);
  // cv::ORB groups by octave (stable); ours keeps the extractor's order: compare by position.
  std::map<std::tuple<float, float, int>, int> row;
  for (size_t i = 0; i < ours.keypoints.size(); ++i) {
    const cv::KeyPoint& k = ours.keypoints[i];
    row[{k.pt.x, k.pt.y, k.octave}] = static_cast<int>(i);
  }
  int equal = 0, compared = 0;
  for (size_t i = 0; i < kps.size(); ++i) {
    const auto it = row.find({kps[i].pt.x, kps[i].pt.y, kps[i].octave});
    if (it == row.end()) continue;
    ++compared;
    equal += cv::norm(theirs.row(static_cast<int>(i)), ours.descriptors.row(it->second), cv::NORM_HAMMING) == 0;
  }
  std::printf("rbrief: %d of %d descriptors bit-identical to cv::ORB::compute\n", equal, compared);
  EXPECT_GE(compared, 480);
  // Measured: all identical; allow rare rounding differences of the level coordinates.
  EXPECT_GE(equal, compared - 5);
}

TEST(FeatureExtractor, ParallelEqualsSequentialInConfigurationOrder) {
  FeatureOptions o;
  o.detectors = {"censure", "orb", "gftt"};
  o.line_detectors = {"lsd"};
  o.parallel = false;
  FeatureExtractor sequential(o);
  o.parallel = true;
  FeatureExtractor parallel(o);
  const cv::Mat gray = test::MakeTexturedImage();
  const FrameFeatures a = sequential.Extract(gray);
  // The parallel extractor hands its jobs out longest first by the times of the frames before, so
  // the order changes after the first frame: every frame must still give the same features.
  for (int frame = 0; frame < 3; ++frame) {
    std::map<std::string, double> ms;
    const FrameFeatures b = parallel.Extract(gray, &ms);
    ASSERT_EQ(b.points.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(b.points[i].detector, o.detectors[i]);
      ASSERT_EQ(a.points[i].keypoints.size(), b.points[i].keypoints.size());
      for (size_t j = 0; j < a.points[i].keypoints.size(); ++j) {
        EXPECT_EQ(a.points[i].keypoints[j].pt, b.points[i].keypoints[j].pt);
        EXPECT_EQ(a.points[i].keypoints[j].angle, b.points[i].keypoints[j].angle);
      }
      EXPECT_EQ(cv::norm(a.points[i].descriptors, b.points[i].descriptors, cv::NORM_HAMMING), 0.0);
    }
    ASSERT_EQ(b.lines.size(), 1u);
    ASSERT_EQ(a.lines[0].keylines.size(), b.lines[0].keylines.size());
    EXPECT_GT(b.lines[0].keylines.size(), 0u);
    EXPECT_EQ(cv::norm(a.lines[0].descriptors, b.lines[0].descriptors, cv::NORM_HAMMING), 0.0);
    for (const char* stage : {"images", "detect.orb", "detect.gftt", "detect.censure", "detect.lsd", "describe.rbrief",
                              "describe.lbd", "extraction"}) {
      EXPECT_GT(ms.count(stage) ? ms.at(stage) : 0.0, 0.0) << stage;
    }
  }
}

TEST(FeatureOptions, PointSectionsLoadFromYamlAndNameBadKeys) {
  FeatureOptions o;
  ApplyYamlText(
      "features:\n  detectors: [orb, gftt, censure]\n  parallel: false\n"
      "  gftt: {max_features: 300, quality_level: 0.02, min_distance_px: 5, size_px: 25}\n"
      "  censure: {shape: box, num_scales: 9, response_threshold: 4, line_threshold: 8}\n"
      "  grid: {enabled: false, columns: 32, rows: 24, relative_threshold: 0.5}\n",
      "p.yaml", VisitOf(&o), "features");
  o.Validate();
  EXPECT_FALSE(o.parallel);
  EXPECT_EQ(o.gftt.max_features, 300);
  EXPECT_DOUBLE_EQ(o.gftt.size_px, 25.0);
  EXPECT_EQ(o.censure.shape, "box");
  EXPECT_EQ(o.censure.num_scales, 9);
  EXPECT_FALSE(o.grid.enabled);
  EXPECT_EQ(o.grid.columns, 32);
  EXPECT_DOUBLE_EQ(o.grid.relative_threshold, 0.5);
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"features:\n  gftt: {quality_level: 0}\n", "features.gftt.quality_level"},
           {"features:\n  censure: {shape: octagon}\n", "features.censure.shape"},
           {"features:\n  censure: {num_scales: 2}\n", "features.censure.num_scales"},
           {"features:\n  grid: {relative_threshold: 1.5}\n", "features.grid.relative_threshold"},
           {"features:\n  grid: {candidate_factor: 0.5}\n", "features.grid.candidate_factor"}}) {
    FeatureOptions bad;
    try {
      ApplyYamlText(yaml, "p.yaml", VisitOf(&bad), "features");
      bad.Validate();
      ADD_FAILURE() << "expected ConfigError for " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// --- CenSurE internals --------------------------------------------------------------------------

TEST(CensureFilters, BoxAndDiamondSumsAreExact) {
  cv::Mat img(61, 83, CV_8UC1);
  cv::RNG(5).fill(img, cv::RNG::UNIFORM, 0, 256);
  internal::CensureIntegrals ig;
  ig.Compute(img, true);
  for (int b : {0, 1, 4, 9}) {
    for (int y = b + 1; y + b < img.rows; y += 3) {
      for (int x = b; x + b < img.cols; x += 4) {
        int expected = 0;
        for (int dy = -b; dy <= b; ++dy) {
          for (int dx = -(b - std::abs(dy)); dx <= b - std::abs(dy); ++dx) expected += img.at<uint8_t>(y + dy, x + dx);
        }
        ASSERT_EQ(ig.DiamondSum(x, y, b), expected) << "b " << b << " at " << x << "," << y;
        if (y >= b && y + b < img.rows) {
          const int box = static_cast<int>(cv::sum(img(cv::Rect(x - b, y - b, 2 * b + 1, 2 * b + 1)))[0]);
          ASSERT_EQ(ig.BoxSum(x, y, b), box);
        }
      }
    }
  }
}

TEST(CensureFilters, ResponseIsContrastAtMatchingScaleAndZeroOnFlat) {
  // A bright disc on a flat background: the strongest scale grows with the disc; the response is
  // in grey levels (inner mean - surround mean) and zero on a flat image.
  for (const auto& [shape, star] : {std::pair<const char*, bool>{"box", false}, {"star", true}}) {
    std::vector<int> best_scale;
    for (int radius : {3, 6, 10}) {
      cv::Mat img(120, 120, CV_8UC1, cv::Scalar(50));
      cv::circle(img, {60, 60}, radius, cv::Scalar(150), cv::FILLED);
      const auto scales = internal::MakeCensureScales(9, star);
      internal::CensureIntegrals ig;
      ig.Compute(img, star);
      std::vector<cv::Mat> r;
      internal::ComputeCensureResponses(ig, scales, scales.back().margin, &r);
      int best = 0;
      for (size_t s = 0; s < r.size(); ++s) {
        if (r[s].at<float>(60, 60) > r[best].at<float>(60, 60)) best = static_cast<int>(s);
      }
      const float peak = r[best].at<float>(60, 60);
      EXPECT_GT(peak, 40.f) << shape << " radius " << radius;
      EXPECT_LE(peak, 100.f + 1e-3f) << shape;
      EXPECT_NEAR(r[best].at<float>(scales.back().margin, scales.back().margin), 0.f, 1e-4f);
      best_scale.push_back(scales[best].n);
    }
    std::printf("%s: best n for disc radius 3, 6, 10: %d %d %d\n", shape, best_scale[0], best_scale[1], best_scale[2]);
    EXPECT_LT(best_scale[0], best_scale[1]) << shape;
    EXPECT_LT(best_scale[1], best_scale[2]) << shape;
  }
}

TEST(Censure, LineSuppressionRejectsEdgesNotBlobs) {
  // Thin bright bars give strong centre-surround responses along their length; the edge test must
  // remove those and keep the isolated square blobs.
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(60));
  cv::line(img, {40, 60}, {280, 60}, cv::Scalar(200), 3);
  cv::line(img, {60, 90}, {60, 220}, cv::Scalar(200), 3);
  for (int i = 0; i < 4; ++i) cv::rectangle(img, cv::Rect(110 + 45 * i, 130, 9, 9), cv::Scalar(220), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  // Noise makes local maxima along the bars (a perfectly uniform bar has none, the NMS being
  // strict).
  cv::Mat noise(img.size(), CV_16SC1);
  cv::RNG(3).fill(noise, cv::RNG::NORMAL, 0, 4);
  cv::add(img, noise, img, cv::noArray(), CV_8U);
  const FrameImages images(img, 1.2, 8);
  auto count_on_bars = [&](double line_threshold, int* blobs) {
    FeatureOptions o;
    o.censure.line_threshold = line_threshold;
    auto censure = CreateDetector("censure", o);
    std::vector<cv::KeyPoint> kps;
    censure->Detect(images, 500, &kps);
    int on_bars = 0;
    std::set<int> squares;
    for (const cv::KeyPoint& k : kps) {
      // Along the bars, away from their ends (a bar's end is a legitimate blob-like corner).
      on_bars += (std::abs(k.pt.y - 60) < 6 && k.pt.x > 52 && k.pt.x < 268) ||
                 (std::abs(k.pt.x - 60) < 6 && k.pt.y > 102 && k.pt.y < 208);
      const int i = cvRound((k.pt.x - 114) / 45);
      if (i >= 0 && i < 4 && cv::norm(k.pt - cv::Point2f(114.f + 45 * i, 134.f)) < 3) squares.insert(i);
    }
    *blobs = static_cast<int>(squares.size());
    return on_bars;
  };
  int blobs_off = 0, blobs_on = 0;
  const int bars_without = count_on_bars(1e9, &blobs_off);
  const int bars_with = count_on_bars(10.0, &blobs_on);
  std::printf("censure on bars: %d without line suppression, %d with; blobs %d / %d\n", bars_without, bars_with,
              blobs_off, blobs_on);
  EXPECT_GE(bars_without, 10);
  EXPECT_EQ(bars_with, 0);
  EXPECT_EQ(blobs_on, 4);
}

}  // namespace
}  // namespace mmvo
