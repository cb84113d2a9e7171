// The `lbd` line descriptor: matching quality between views related by a known homography, row
// alignment, empty input and errors.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "features/line_views.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/features/line_matcher.h"

namespace mmvo {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

FeatureOptions WithLbd(const std::string& variant) {
  FeatureOptions o;
  o.lbd.variant = variant;
  return o;
}

class LbdVariant : public testing::TestWithParam<std::string> {};

// Both variants on the textured scene under a small (4 deg, x1.05) and a larger (15 deg) motion;
// measured precision 0.95-0.98, recall 0.77-0.88 of the matchable segments.
TEST_P(LbdVariant, MatchesAcrossAKnownHomography) {
  const FeatureOptions options = WithLbd(GetParam());
  for (const double angle_deg : {4.0, 15.0}) {
    const test::ViewPair views = test::MakeViewPair(test::TestHomography(angle_deg));
    const LineFeatures first = test::DetectAndDescribe(views.first, options);
    const LineFeatures second = test::DetectAndDescribe(views.second, options);
    ASSERT_EQ(first.descriptors.rows, static_cast<int>(first.keylines.size()));
    ASSERT_EQ(second.descriptors.rows, static_cast<int>(second.keylines.size()));
    ASSERT_GE(first.keylines.size(), 140u);
    auto matcher = CreateLineMatcher(MatcherOptions{});
    matcher->SetSource(first.descriptors);
    const std::vector<FeatureMatch> matches = matcher->Match(second.descriptors);
    const int correct = test::CountCorrectLines(matches, first, second, views.H_second_first);
    const int matchable = test::Matchable(first, second, views.H_second_first);
    const double precision = matches.empty() ? 0.0 : static_cast<double>(correct) / matches.size();
    const double recall = static_cast<double>(correct) / matchable;
    std::printf("lbd %-6s rotation %4.1f deg: %zu matches, %d correct, precision %.3f, recall %.3f of %d matchable\n",
                GetParam().c_str(), angle_deg, matches.size(), correct, precision, recall, matchable);
    EXPECT_GE(matchable, 90);
    EXPECT_GE(precision, 0.85);
    EXPECT_GE(recall, angle_deg < 10 ? 0.7 : 0.6);
  }
}

TEST_P(LbdVariant, RowsStayAlignedWithTheirSegments) {
  const cv::Mat gray = test::MakeTexturedImage();
  FeatureOptions options = WithLbd(GetParam());
  options.lsd.max_lines = 30;
  const LineFeatures all = test::DetectAndDescribe(gray, options);
  ASSERT_EQ(all.keylines.size(), 30u);
  auto lbd = CreateLineDescriptor("lbd", options);
  EXPECT_EQ(lbd->DescriptorBytes(), 32);
  // Each row describes its segment: describe them one at a time, in reverse order.
  for (int i = 29; i >= 0; --i) {
    LineFeatures one;
    one.keylines = {all.keylines[i]};
    one.widths_px = {all.widths_px[i]};
    lbd->Compute(gray, &one);
    ASSERT_EQ(one.descriptors.rows, 1);
    EXPECT_EQ(cv::norm(one.descriptors, all.descriptors.row(i), cv::NORM_HAMMING), 0.0) << i;
  }
  // Segments reaching outside the image are described too (samples clamp to the border).
  LineFeatures outside = all;
  outside.keylines.resize(1);
  outside.widths_px.resize(1);
  outside.keylines[0].startPointX = outside.keylines[0].sPointInOctaveX = -40.f;
  lbd->Compute(gray, &outside);
  EXPECT_EQ(outside.descriptors.rows, 1);
}

TEST_P(LbdVariant, SegmentDirectionIsPartOfTheDescriptor) {
  // Detectors orient segments by their gradient, so the same edge seen again keeps its direction;
  // reversing it gives a different code.
  const cv::Mat gray = test::MakeTexturedImage();
  FeatureOptions options = WithLbd(GetParam());
  options.lsd.max_lines = 10;
  LineFeatures lines = test::DetectAndDescribe(gray, options);
  LineFeatures reversed = lines;
  for (auto& k : reversed.keylines) {
    std::swap(k.startPointX, k.endPointX);
    std::swap(k.startPointY, k.endPointY);
    k.sPointInOctaveX = k.startPointX;
    k.sPointInOctaveY = k.startPointY;
    k.ePointInOctaveX = k.endPointX;
    k.ePointInOctaveY = k.endPointY;
    k.angle = std::atan2(k.endPointY - k.startPointY, k.endPointX - k.startPointX);
  }
  CreateLineDescriptor("lbd", options)->Compute(gray, &reversed);
  for (int i = 0; i < 10; ++i) {
    EXPECT_GT(cv::norm(lines.descriptors.row(i), reversed.descriptors.row(i), cv::NORM_HAMMING), 40.0) << i;
  }
}

TEST_P(LbdVariant, EmptyInputGivesAnEmptyWellFormedMatrixSilently) {
  auto lbd = CreateLineDescriptor("lbd", WithLbd(GetParam()));
  LineFeatures none;
  testing::internal::CaptureStdout();
  lbd->Compute(test::MakeTexturedImage(), &none);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");  // OpenCV prints for an empty list
  EXPECT_EQ(none.descriptors.rows, 0);
  EXPECT_EQ(none.descriptors.cols, 32);
  EXPECT_EQ(none.descriptors.type(), CV_8UC1);
}

TEST_P(LbdVariant, RejectsWhatItCannotDescribe) {
  const cv::Mat gray = test::MakeTexturedImage();
  FeatureOptions options = WithLbd(GetParam());
  options.lsd.max_lines = 3;
  const LineFeatures good = test::DetectAndDescribe(gray, options);
  auto lbd = CreateLineDescriptor("lbd", options);
  const auto message_of = [&](LineFeatures lines, const cv::Mat& image) -> std::string {
    try {
      lbd->Compute(image, &lines);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "";
  };
  LineFeatures deep = good;
  deep.keylines[1].octave = 2;
  EXPECT_TRUE(Contains(message_of(deep, gray), "lbd: keyline 1 has octave 2; only octave 0 is described"));
  LineFeatures unaligned = good;
  unaligned.widths_px.pop_back();
  EXPECT_TRUE(Contains(message_of(unaligned, gray), "lbd: 3 keylines but 2 widths"));
  cv::Mat color;
  cv::cvtColor(gray, color, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(Contains(message_of(good, color), "lbd: expected a non-empty CV_8UC1 image"));
}

INSTANTIATE_TEST_SUITE_P(BothVariants, LbdVariant, testing::Values("bands", "opencv"));

TEST(LbdOptions, ReadFromYamlAndChecked) {
  FeatureOptions o;
  ApplyYamlText("features:\n  lbd:\n    variant: opencv\n    band_width_px: 5\n", "pipeline.yaml", VisitOf(&o),
                "features");
  o.Validate();
  EXPECT_EQ(o.lbd.variant, "opencv");
  EXPECT_EQ(o.lbd.band_width_px, 5);
  EXPECT_EQ(o.lbd.samples_along, 32);  // default kept
  try {
    FeatureOptions bad;
    ApplyYamlText("features:\n  lbd:\n    variant: float\n", "pipeline.yaml", VisitOf(&bad), "features");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(),
                         "pipeline.yaml: features.lbd.variant: unknown value 'float'; valid values: "
                         "bands, opencv"))
        << e.what();
  }
  FeatureOptions bad;
  bad.lbd.samples_along = 0;
  try {
    CreateLineDescriptor("lbd", bad);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "features.lbd.samples_along")) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
