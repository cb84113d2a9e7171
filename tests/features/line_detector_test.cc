// The `lsd` line detector: geometry against drawn and rendered straight edges, KeyLine contents,
// options and errors, and its wiring into FeatureExtractor.
#include "mmvo/features/line_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "features/line_scenes.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/features/extractor.h"

namespace mmvo {
namespace {

using cv::line_descriptor::KeyLine;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

LineFeatures Detect(const std::string& variant, const cv::Mat& gray, int max_lines = 150) {
  FeatureOptions o;
  o.lsd.variant = variant;
  o.lsd.max_lines = max_lines;
  LineFeatures lines;
  CreateLineDetector("lsd", o)->Detect(gray, &lines);
  return lines;
}

// Every field of every KeyLine as OpenCV's line_descriptor fills it for octave 0.
void CheckKeyLines(const LineFeatures& lines, cv::Size size) {
  ASSERT_EQ(lines.widths_px.size(), lines.keylines.size());
  for (size_t i = 0; i < lines.keylines.size(); ++i) {
    const KeyLine& k = lines.keylines[i];
    SCOPED_TRACE("keyline " + std::to_string(i));
    const float dx = k.endPointX - k.startPointX, dy = k.endPointY - k.startPointY;
    EXPECT_EQ(k.class_id, static_cast<int>(i));
    EXPECT_EQ(k.octave, 0);
    EXPECT_FLOAT_EQ(k.sPointInOctaveX, k.startPointX);
    EXPECT_FLOAT_EQ(k.sPointInOctaveY, k.startPointY);
    EXPECT_FLOAT_EQ(k.ePointInOctaveX, k.endPointX);
    EXPECT_FLOAT_EQ(k.ePointInOctaveY, k.endPointY);
    EXPECT_NEAR(k.lineLength, std::hypot(dx, dy), 1e-3);
    EXPECT_NEAR(k.angle, std::atan2(dy, dx), 1e-5);
    EXPECT_NEAR(k.response, k.lineLength / std::max(size.width, size.height), 1e-6);
    EXPECT_NEAR(k.pt.x, 0.5f * (k.startPointX + k.endPointX), 1e-3);
    EXPECT_NEAR(k.pt.y, 0.5f * (k.startPointY + k.endPointY), 1e-3);
    EXPECT_EQ(k.numOfPixels, std::max(std::abs(cvRound(k.endPointX) - cvRound(k.startPointX)),
                                      std::abs(cvRound(k.endPointY) - cvRound(k.startPointY))) +
                                 1);
    EXPECT_GT(lines.widths_px[i], 0.f);
    EXPECT_TRUE(std::isfinite(lines.widths_px[i]));
    if (i > 0) {
      EXPECT_LE(k.lineLength, lines.keylines[i - 1].lineLength);  // longest first
    }
  }
}

// Mean intensity at `offset_px` along the normal n = (dy, -dx) of the unit direction, over the
// middle half of the segment.
double SideMean(const cv::Mat& gray, const KeyLine& k, double offset_px) {
  const double dx = (k.endPointX - k.startPointX) / k.lineLength, dy = (k.endPointY - k.startPointY) / k.lineLength;
  double sum = 0;
  int n = 0;
  for (double t = 0.25; t <= 0.75; t += 0.05) {
    const double x = k.startPointX + t * (k.endPointX - k.startPointX) + offset_px * dy;
    const double y = k.startPointY + t * (k.endPointY - k.startPointY) - offset_px * dx;
    const int xi = cvRound(x), yi = cvRound(y);
    if (xi < 0 || yi < 0 || xi >= gray.cols || yi >= gray.rows) continue;
    sum += gray.at<uint8_t>(yi, xi);
    ++n;
  }
  return n ? sum / n : 0.0;
}

struct EdgeStats {
  int on_edge = 0, off_edge = 0, covered = 0, brighter_left = 0;
  double max_perp_px = 0, max_angle_deg = 0;
};

// Compares segments of at least 20 px with the scene's true edges.
EdgeStats Compare(const test::EdgeScene& scene, const LineFeatures& lines) {
  EdgeStats s;
  std::vector<double> coverage(scene.edges.size(), 0.0);
  for (const KeyLine& k : lines.keylines) {
    if (k.lineLength < 20) continue;
    const int e = test::EdgeOf(scene.edges, k);
    if (e < 0) {
      ++s.off_edge;
      continue;
    }
    ++s.on_edge;
    const test::TrueEdge& edge = scene.edges[e];
    const cv::Point2d p = test::StartOf(k), q = test::EndOf(k);
    s.max_perp_px = std::max({s.max_perp_px, test::LineDistance(edge, p), test::LineDistance(edge, q)});
    s.max_angle_deg = std::max(s.max_angle_deg, test::AngleDiffDeg(edge, p, q));
    coverage[e] += test::Coverage(edge, p, q);
    if (SideMean(scene.gray, k, 2.0) > SideMean(scene.gray, k, -2.0)) ++s.brighter_left;
  }
  for (double c : coverage) s.covered += c > 0.5;
  return s;
}

class LsdVariant : public testing::TestWithParam<std::string> {};

TEST_P(LsdVariant, FindsDrawnEdgesWithinOnePixelAndOneDegree) {
  // A clean scene and a blurred, noisier one (sigma 1 px blur, noise sigma 6 grey levels).
  test::EdgeScene sharp = test::MakeEdgeScene(7, 3.0);
  test::EdgeScene soft = test::MakeEdgeScene(11, 0.0);
  cv::GaussianBlur(soft.gray, soft.gray, cv::Size(0, 0), 1.0);
  cv::Mat noise(soft.gray.size(), CV_16SC1);
  cv::RNG(3).fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::add(soft.gray, noise, soft.gray, cv::noArray(), CV_8U);
  for (const test::EdgeScene* scene : {&sharp, &soft}) {
    SCOPED_TRACE(scene == &sharp ? "sharp scene" : "soft scene");
    const LineFeatures lines = Detect(GetParam(), scene->gray);
    CheckKeyLines(lines, scene->gray.size());
    const EdgeStats s = Compare(*scene, lines);
    std::printf(
        "lsd %-8s %s: %zu segments, %d on edges (max perpendicular %.3f px, max angle %.3f deg), "
        "%d off edges, %d/%zu edges covered > 50%%\n",
        GetParam().c_str(), scene == &sharp ? "sharp" : "soft ", lines.keylines.size(), s.on_edge, s.max_perp_px,
        s.max_angle_deg, s.off_edge, s.covered, scene->edges.size());
    EXPECT_LE(s.max_perp_px, 1.0);
    EXPECT_LE(s.max_angle_deg, 1.0);
    EXPECT_EQ(s.off_edge, 0);               // nothing else in the scene is straight
    EXPECT_GE(s.covered, 46);               // of 48 polygon sides
    EXPECT_EQ(s.brighter_left, s.on_edge);  // LSD's orientation convention
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, LsdVariant, testing::Values("grow", "half_res", "faithful"));

TEST(LsdDetector, FlatTinyAndInvalidImages) {
  for (const std::string variant : {"grow", "half_res", "faithful"}) {
    EXPECT_TRUE(Detect(variant, cv::Mat(480, 640, CV_8UC1, cv::Scalar(90))).keylines.empty()) << variant;
    EXPECT_TRUE(Detect(variant, cv::Mat(3, 3, CV_8UC1, cv::Scalar(90))).keylines.empty()) << variant;
    for (const cv::Mat& bad : {cv::Mat(), cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0))}) {
      try {
        Detect(variant, bad);
        ADD_FAILURE() << "expected InvalidInput";
      } catch (const InvalidInput& e) {
        EXPECT_TRUE(Contains(e.what(), "lsd: expected a non-empty CV_8UC1 image")) << e.what();
      }
    }
  }
}

TEST(LsdDetector, KeepsTheLongestAndDropsTheShort) {
  const cv::Mat gray = test::MakeEdgeScene().gray;
  for (const std::string variant : {"grow", "faithful"}) {
    const LineFeatures all = Detect(variant, gray, 0);
    const LineFeatures top = Detect(variant, gray, 20);
    ASSERT_GT(all.keylines.size(), 20u) << variant;
    ASSERT_EQ(top.keylines.size(), 20u) << variant;
    for (size_t i = 0; i < 20; ++i) {
      EXPECT_FLOAT_EQ(top.keylines[i].lineLength, all.keylines[i].lineLength) << variant << " " << i;
    }
    FeatureOptions o;
    o.lsd.variant = variant;
    o.lsd.min_length_px = 70;
    LineFeatures longer;
    CreateLineDetector("lsd", o)->Detect(gray, &longer);
    EXPECT_GT(longer.keylines.size(), 0u);
    EXPECT_LT(longer.keylines.size(), all.keylines.size());
    // Selection precedes refinement, which may move an endpoint by a fraction of a pixel.
    for (const KeyLine& k : longer.keylines) EXPECT_GE(k.lineLength, 69.f) << variant;
  }
}

TEST(LsdDetector, IsDeterministic) {
  const cv::Mat gray = test::MakeEdgeScene().gray;
  FeatureOptions o;
  auto detector = CreateLineDetector("lsd", o);
  LineFeatures a, b;
  detector->Detect(gray, &a);
  detector->Detect(gray, &b);
  ASSERT_EQ(a.keylines.size(), b.keylines.size());
  for (size_t i = 0; i < a.keylines.size(); ++i) {
    EXPECT_EQ(a.keylines[i].startPointX, b.keylines[i].startPointX);
    EXPECT_EQ(a.keylines[i].endPointY, b.keylines[i].endPointY);
    EXPECT_EQ(a.widths_px[i], b.widths_px[i]);
  }
}

TEST(LsdDetector, HalfResolutionWidthsAgreeWithFaithfulOnes) {
  // The widths feed FEF²'s cluster regions, so the variants should report similar ones.
  const test::EdgeScene scene = test::MakeEdgeScene();
  const LineFeatures faithful = Detect("faithful", scene.gray);
  for (const std::string variant : {"grow", "half_res"}) {
    const LineFeatures fast = Detect(variant, scene.gray);
    std::vector<double> ratio;
    for (size_t i = 0; i < fast.keylines.size(); ++i) {
      const int e = test::EdgeOf(scene.edges, fast.keylines[i]);
      for (size_t j = 0; e >= 0 && j < faithful.keylines.size(); ++j) {
        if (test::EdgeOf(scene.edges, faithful.keylines[j]) == e) {
          ratio.push_back(fast.widths_px[i] / faithful.widths_px[j]);
          break;
        }
      }
    }
    ASSERT_GE(ratio.size(), 40u) << variant;
    std::sort(ratio.begin(), ratio.end());
    const double median = ratio[ratio.size() / 2];
    std::printf("lsd %s / faithful width ratio: median %.2f over %zu edges\n", variant.c_str(), median, ratio.size());
    EXPECT_NEAR(median, 1.0, 0.25) << variant;
  }
}

TEST(LsdOptions, ReadFromYamlAndChecked) {
  FeatureOptions o;
  ApplyYamlText(
      "features:\n  line_detectors: [lsd]\n  lsd:\n    variant: faithful\n    refine: none\n"
      "    max_lines: 0\n",
      "pipeline.yaml", VisitOf(&o), "features");
  o.Validate();
  EXPECT_EQ(o.lsd.variant, "faithful");
  EXPECT_EQ(o.lsd.refine, "none");
  EXPECT_EQ(o.lsd.max_lines, 0);
  EXPECT_DOUBLE_EQ(o.lsd.scale, 0.8);  // default kept
  try {
    FeatureOptions bad;
    ApplyYamlText("features:\n  lsd:\n    variant: fld\n", "pipeline.yaml", VisitOf(&bad), "features");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(),
                         "pipeline.yaml: features.lsd.variant: unknown value 'fld'; valid values: "
                         "grow, half_res, faithful"))
        << e.what();
  }
  FeatureOptions bad;
  bad.lsd.scale = 0.0;
  try {
    bad.Validate();
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.lsd.scale")) << e.what();
  }
  bad = FeatureOptions{};
  bad.lsd.max_lines = -1;
  try {
    CreateLineDetector("lsd", bad);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.lsd.max_lines")) << e.what();
  }
}

TEST(LineRegistry, UnknownNamesListTheRegisteredOnes) {
  try {
    CreateLineDetector("edlines", FeatureOptions{});
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.line_detectors: unknown line detector 'edlines' (registered: lsd)"))
        << e.what();
  }
  try {
    CreateLineDescriptor("msld", FeatureOptions{});
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.line_descriptor: unknown line descriptor 'msld' (registered: lbd)"))
        << e.what();
  }
  FeatureOptions o;
  o.line_detectors = {"lsd", "fld"};
  try {
    FeatureExtractor extractor(o);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.line_detectors: unknown line detector 'fld' (registered: lsd)"))
        << e.what();
  }
  EXPECT_EQ(RegisteredLineDetectors(), std::vector<std::string>{"lsd"});
  EXPECT_EQ(RegisteredLineDescriptors(), std::vector<std::string>{"lbd"});
}

TEST(FeatureExtractorLines, YieldsDescribedLinesAndTheirTimes) {
  FeatureOptions o;
  ApplyYamlText("features:\n  line_detectors: [lsd]\n  line_descriptor: lbd\n", "pipeline.yaml", VisitOf(&o),
                "features");
  FeatureExtractor extractor(o);
  const test::EdgeScene scene = test::MakeEdgeScene();
  std::map<std::string, double> ms;
  const FrameFeatures f = extractor.Extract(scene.gray, &ms);
  ASSERT_EQ(f.lines.size(), 1u);
  const LineFeatures& lines = f.lines[0];
  EXPECT_EQ(lines.detector, "lsd");
  EXPECT_GE(lines.keylines.size(), 48u);
  EXPECT_EQ(f.NumLines(), static_cast<int>(lines.keylines.size()));
  EXPECT_EQ(lines.widths_px.size(), lines.keylines.size());
  EXPECT_EQ(lines.descriptors.rows, static_cast<int>(lines.keylines.size()));
  EXPECT_EQ(lines.descriptors.cols, 32);
  EXPECT_EQ(lines.descriptors.type(), CV_8UC1);
  ASSERT_TRUE(ms.count("detect.lsd") && ms.count("describe.lbd") && ms.count("extraction"));
  EXPECT_GT(ms.at("detect.lsd"), 0.0);
  EXPECT_GT(ms.at("describe.lbd"), 0.0);
  EXPECT_GE(ms.at("extraction"), ms.at("detect.lsd") + ms.at("describe.lbd"));
  // A frame without structure: no lines, an empty but well-formed descriptor matrix.
  const FrameFeatures flat = extractor.Extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
  ASSERT_EQ(flat.lines.size(), 1u);
  EXPECT_TRUE(flat.lines[0].keylines.empty());
  EXPECT_EQ(flat.lines[0].descriptors.rows, 0);
  EXPECT_EQ(flat.lines[0].descriptors.cols, 32);
}

}  // namespace
}  // namespace mmvo
