#include "mmvo/features/extractor.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "features/synthetic_views.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

std::string ConfigErrorOf(const FeatureOptions& options) {
  try {
    FeatureExtractor extractor(options);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(FeatureExtractor, OrbFindsManyWellSpreadFeatures) {
  const cv::Mat gray = test::MakeTexturedImage();
  FeatureExtractor extractor{FeatureOptions{}};
  const FrameFeatures f = extractor.Extract(gray);
  ASSERT_EQ(f.points.size(), 1u);
  const PointFeatures& orb = f.points[0];
  EXPECT_EQ(orb.detector, "orb");
  const int n = static_cast<int>(orb.keypoints.size());
  EXPECT_GE(n, 400);
  EXPECT_LE(n, 500);  // max_features
  EXPECT_EQ(f.NumPoints(), n);
  EXPECT_EQ(f.NumLines(), 0);
  ASSERT_EQ(orb.descriptors.rows, n);
  EXPECT_EQ(orb.descriptors.cols, 32);
  EXPECT_EQ(orb.descriptors.type(), CV_8UC1);

  // 8 x 6 cells of 80 x 80 px.
  std::set<int> cells;
  std::set<int> octaves;
  for (const cv::KeyPoint& k : orb.keypoints) {
    ASSERT_GE(k.pt.x, 0.f);
    ASSERT_LT(k.pt.x, 640.f);
    ASSERT_GE(k.pt.y, 0.f);
    ASSERT_LT(k.pt.y, 480.f);
    EXPECT_GE(k.angle, 0.f);
    EXPECT_LT(k.angle, 360.f);
    EXPECT_GT(k.size, 0.f);
    EXPECT_GE(k.octave, 0);
    EXPECT_LT(k.octave, 8);
    cells.insert(static_cast<int>(k.pt.y / 80) * 8 + static_cast<int>(k.pt.x / 80));
    octaves.insert(k.octave);
  }
  std::printf("orb: %d keypoints, %zu of 48 cells, %zu octaves\n", n, cells.size(), octaves.size());
  EXPECT_GE(cells.size(), 29u);   // >= 60 % of 48
  EXPECT_GE(octaves.size(), 4u);  // a multi-scale detector uses the pyramid
}

TEST(FeatureExtractor, ReportsStageTimes) {
  FeatureExtractor extractor{FeatureOptions{}};
  std::map<std::string, double> ms{{"other.stage", 7.0}};
  extractor.Extract(test::MakeTexturedImage(), &ms);
  ASSERT_EQ(ms.size(), 5u);
  EXPECT_DOUBLE_EQ(ms.at("other.stage"), 7.0);  // untouched
  EXPECT_GT(ms.at("images"), 0.0);
  EXPECT_GT(ms.at("detect.orb"), 0.0);
  EXPECT_GT(ms.at("describe.rbrief"), 0.0);
  // One detector runs on the calling thread: the stages add up; oFAST builds the pyramid, so
  // "images" is inside "detect.orb".
  EXPECT_GE(ms.at("extraction"), ms.at("detect.orb") + ms.at("describe.rbrief"));
  EXPECT_LE(ms.at("images"), ms.at("detect.orb"));
  // GFTT reads only the grey image and describes at level 0: no pyramid is built.
  FeatureOptions gftt_only;
  gftt_only.detectors = {"gftt"};
  FeatureExtractor gftt{gftt_only};
  std::map<std::string, double> gftt_ms;
  gftt.Extract(test::MakeTexturedImage(), &gftt_ms);
  EXPECT_EQ(gftt_ms.at("images"), 0.0);
  EXPECT_GT(gftt_ms.at("detect.gftt"), 0.0);
}

TEST(FeatureExtractor, IsDeterministic) {
  FeatureExtractor extractor{FeatureOptions{}};
  const cv::Mat gray = test::MakeTexturedImage();
  const FrameFeatures a = extractor.Extract(gray), b = extractor.Extract(gray);
  ASSERT_EQ(a.points[0].keypoints.size(), b.points[0].keypoints.size());
  EXPECT_EQ(cv::norm(a.points[0].descriptors, b.points[0].descriptors, cv::NORM_HAMMING), 0.0);
}

TEST(FeatureExtractor, OrbOptionsAreUsed) {
  FeatureOptions options;
  options.orb.max_features = 120;
  options.orb.levels = 1;
  FeatureExtractor extractor(options);
  const FrameFeatures f = extractor.Extract(test::MakeTexturedImage());
  EXPECT_LE(f.NumPoints(), 120);
  EXPECT_GE(f.NumPoints(), 100);
  for (const cv::KeyPoint& k : f.points[0].keypoints) EXPECT_EQ(k.octave, 0);
}

TEST(FeatureExtractor, FlatImageGivesNoFeaturesAndAlignedEmptyDescriptors) {
  FeatureExtractor extractor{FeatureOptions{}};
  const FrameFeatures f = extractor.Extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_EQ(f.points[0].keypoints.size(), 0u);
  EXPECT_EQ(f.points[0].descriptors.rows, 0);
  EXPECT_EQ(f.points[0].descriptors.cols, 32);
}

TEST(FeatureExtractor, RejectsNonGrayImages) {
  FeatureExtractor extractor{FeatureOptions{}};
  cv::Mat color;
  cv::cvtColor(test::MakeTexturedImage(), color, cv::COLOR_GRAY2BGR);
  for (const cv::Mat& bad : {color, cv::Mat(), cv::Mat(480, 640, CV_16UC1, cv::Scalar(0))}) {
    try {
      extractor.Extract(bad);
      ADD_FAILURE() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
      EXPECT_TRUE(Contains(e.what(), "CV_8UC1")) << e.what();
    }
  }
  try {
    extractor.Extract(color);
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "640x480 image of type CV_8UC3")) << e.what();
  }
}

TEST(FeatureOptions, UnknownNamesListTheRegisteredOnes) {
  FeatureOptions o;
  o.detectors = {"orb", "sift"};
  std::string e = ConfigErrorOf(o);
  EXPECT_TRUE(Contains(e, "features.detectors: unknown detector 'sift' (registered: orb, gftt, censure")) << e;

  o = FeatureOptions{};
  o.descriptor = "surf";
  e = ConfigErrorOf(o);
  EXPECT_TRUE(Contains(e, "descriptor")) << e;
  EXPECT_TRUE(Contains(e, "'surf'")) << e;
  EXPECT_TRUE(Contains(e, "rbrief")) << e;

  o = FeatureOptions{};
  o.line_detectors = {"edlines"};
  e = ConfigErrorOf(o);
  EXPECT_TRUE(Contains(e, "features.line_detectors: unknown line detector 'edlines' (registered: lsd)")) << e;

  // The registries themselves, used directly.
  try {
    CreateDetector("star", FeatureOptions{});
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& err) {
    EXPECT_TRUE(Contains(err.what(), "unknown detector 'star' (registered: orb, gftt, censure")) << err.what();
  }
  try {
    CreateDescriptor("lbd", FeatureOptions{});
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& err) {
    EXPECT_TRUE(Contains(err.what(), "unknown descriptor 'lbd' (registered: rbrief)")) << err.what();
  }
  try {
    CreateLineDetector("edlines", FeatureOptions{});
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& err) {
    EXPECT_TRUE(Contains(err.what(), "unknown line detector 'edlines' (registered: lsd)")) << err.what();
  }
  const std::vector<std::string> points = RegisteredDetectors();
  ASSERT_GE(points.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(points.begin(), points.begin() + 3),
            (std::vector<std::string>{"orb", "gftt", "censure"}));
  EXPECT_EQ(RegisteredDescriptors(), std::vector<std::string>{"rbrief"});
  EXPECT_EQ(RegisteredLineDetectors(), std::vector<std::string>{"lsd"});
}

TEST(FeatureOptions, EmptyOrDuplicateDetectorsAreErrors) {
  FeatureOptions o;
  o.detectors = {};
  EXPECT_TRUE(Contains(ConfigErrorOf(o), "features.detectors: at least one point detector")) << ConfigErrorOf(o);
  o.detectors = {"orb", "orb"};
  EXPECT_TRUE(Contains(ConfigErrorOf(o), "features.detectors: detector 'orb' listed twice")) << ConfigErrorOf(o);
}

TEST(FeatureOptions, LoadsFromYamlAndChecksRanges) {
  FeatureOptions o;
  ApplyYamlText(
      "features:\n  detectors: [orb]\n  orb:\n    max_features: 800\n    scale_factor: 1.3\n"
      "    score_type: fast\n",
      "pipeline.yaml", VisitOf(&o), "features");
  o.Validate();
  EXPECT_EQ(o.orb.max_features, 800);
  EXPECT_DOUBLE_EQ(o.orb.scale_factor, 1.3);
  EXPECT_EQ(o.orb.score_type, "fast");
  EXPECT_EQ(o.orb.levels, 8);  // default kept

  try {
    FeatureOptions bad;
    ApplyYamlText("features:\n  orb:\n    levels: 0\n", "pipeline.yaml", VisitOf(&bad), "features");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "pipeline.yaml")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "features.orb.levels")) << e.what();
  }
  FeatureOptions bad;
  bad.orb.scale_factor = 1.0;
  const std::string e = ConfigErrorOf(bad);
  EXPECT_TRUE(Contains(e, "orb.scale_factor")) << e;
}

TEST(RbriefDescriptor, RejectsKeypointsItCannotDescribe) {
  const FrameImages gray(test::MakeTexturedImage(), 1.2, 8);
  auto rbrief = CreateDescriptor("rbrief", FeatureOptions{});
  EXPECT_EQ(rbrief->DescriptorBytes(), 32);
  cv::Mat d;
  std::vector<cv::KeyPoint> unoriented{cv::KeyPoint(300.f, 200.f, 31.f)};  // angle -1
  try {
    rbrief->Compute(gray, &unoriented, &d);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "keypoint 0 has no orientation")) << e.what();
  }
  std::vector<cv::KeyPoint> deep{cv::KeyPoint(300.f, 200.f, 31.f, 10.f, 1.f, 8)};
  try {
    rbrief->Compute(gray, &deep, &d);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "octave 8, outside the pyramid [0, 8)")) << e.what();
  }
  // The pyramid must be the one features.orb describes.
  std::vector<cv::KeyPoint> fine{cv::KeyPoint(300.f, 200.f, 31.f, 10.f, 1.f, 0)};
  try {
    rbrief->Compute(FrameImages(test::MakeTexturedImage(), 1.5, 8), &fine, &d);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "features.orb.scale_factor is 1.2")) << e.what();
  }
}

TEST(RbriefDescriptor, DropsBorderKeypointsAndKeepsRowsAligned) {
  const FrameImages gray(test::MakeTexturedImage(), 1.2, 8);
  auto rbrief = CreateDescriptor("rbrief", FeatureOptions{});
  std::vector<cv::KeyPoint> kps{cv::KeyPoint(3.f, 3.f, 31.f, 0.f, 1.f, 0),  // inside the border
                                cv::KeyPoint(320.f, 240.f, 31.f, 45.f, 1.f, 0),
                                cv::KeyPoint(200.f, 100.f, 37.2f, 90.f, 1.f, 1)};
  cv::Mat d;
  rbrief->Compute(gray, &kps, &d);
  ASSERT_EQ(kps.size(), 2u);
  ASSERT_EQ(d.rows, 2);
  // Each row describes its keypoint: recompute one at a time.
  for (size_t i = 0; i < kps.size(); ++i) {
    std::vector<cv::KeyPoint> one{kps[i]};
    cv::Mat d1;
    rbrief->Compute(gray, &one, &d1);
    ASSERT_EQ(d1.rows, 1);
    EXPECT_EQ(cv::norm(d1, d.row(static_cast<int>(i)), cv::NORM_HAMMING), 0.0) << i;
  }
}

// All detectors' sets are described in one call (each level smoothed once): the rows must be those
// of one call per set, keypoints dropped per set, and an empty set keeps its 0 x 32 matrix.
TEST(RbriefDescriptor, ComputeSetsEqualsOneCallPerSet) {
  const cv::Mat image = test::MakeTexturedImage();
  const FrameImages gray(image, 1.2, 8);
  FeatureOptions options;
  FeatureExtractor extractor(options);  // orb: oriented keypoints on several levels
  const std::vector<cv::KeyPoint> all = extractor.Extract(image).points[0].keypoints;
  ASSERT_GT(all.size(), 100u);
  std::set<int> octaves;
  for (const auto& k : all) octaves.insert(k.octave);
  EXPECT_GT(octaves.size(), 3u);
  // Alternate keypoints in two sets, the second with one keypoint too close to the border.
  std::vector<cv::KeyPoint> a, b, empty;
  for (size_t i = 0; i < all.size(); ++i) (i % 2 ? b : a).push_back(all[i]);
  b.insert(b.begin() + 3, cv::KeyPoint(2.f, 2.f, 31.f, 0.f, 1.f, 0));
  auto rbrief = CreateDescriptor("rbrief", options);
  std::vector<cv::KeyPoint> a1 = a, b1 = b, e1 = empty;
  cv::Mat da1, db1, de1;
  rbrief->Compute(gray, &a1, &da1);
  rbrief->Compute(gray, &b1, &db1);
  rbrief->Compute(gray, &e1, &de1);
  cv::Mat da, db, de;
  rbrief->ComputeSets(gray, {&a, &empty, &b}, {&da, &de, &db});
  ASSERT_EQ(a.size(), a1.size());
  ASSERT_EQ(b.size(), b1.size());
  EXPECT_EQ(b.size() + 1, all.size() / 2 + 1);  // the border keypoint is gone
  for (size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i].pt, b1[i].pt) << i;
  EXPECT_EQ(cv::norm(da, da1, cv::NORM_HAMMING), 0.0);
  EXPECT_EQ(cv::norm(db, db1, cv::NORM_HAMMING), 0.0);
  EXPECT_EQ(de.rows, 0);
  EXPECT_EQ(de.cols, 32);
  EXPECT_EQ(de1.cols, 32);
  EXPECT_THROW(rbrief->ComputeSets(gray, {&a}, {&da, &db}), InvalidInput);
}

}  // namespace
}  // namespace mmvo
