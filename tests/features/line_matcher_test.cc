// Line matching: the multi-index hashing matcher against the brute-force one, the selection rule,
// CreateLineMatcher's option checks.
#include "mmvo/features/line_matcher.h"

#include <gtest/gtest.h>

#include "features/line_views.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

MatcherOptions Method(const std::string& method) {
  MatcherOptions o;
  o.method = method;
  return o;
}

// A 32-byte code with the first `bits` bits set.
cv::Mat Code(int bits) {
  cv::Mat c(1, 32, CV_8UC1, cv::Scalar(0));
  for (int b = 0; b < bits; ++b) c.at<uint8_t>(0, b / 8) |= static_cast<uint8_t>(1u << (b % 8));
  return c;
}

TEST(LineMatcher, MultiIndexHashingFindsTheSameMatchesAsBruteForce) {
  // Both searches are exact, so on ties-free data they agree match for match.
  const test::ViewPair views = test::MakeViewPair();
  const FeatureOptions options;
  const LineFeatures first = test::DetectAndDescribe(views.first, options);
  const LineFeatures second = test::DetectAndDescribe(views.second, options);
  for (const bool unique : {true, false}) {
    MatcherOptions bf = Method("brute_force"), mih = Method("mih");
    bf.unique_source = mih.unique_source = unique;
    auto a = CreateLineMatcher(bf), b = CreateLineMatcher(mih);
    EXPECT_EQ(b->Name(), "mih");
    a->SetSource(first.descriptors);
    b->SetSource(first.descriptors);
    const std::vector<FeatureMatch> ma = a->Match(second.descriptors), mb = b->Match(second.descriptors);
    ASSERT_GE(ma.size(), 90u);
    ASSERT_EQ(ma.size(), mb.size()) << "unique_source " << unique;
    for (size_t i = 0; i < ma.size(); ++i) {
      EXPECT_EQ(ma[i].source, mb[i].source) << i;
      EXPECT_EQ(ma[i].target, mb[i].target) << i;
      EXPECT_EQ(ma[i].distance, mb[i].distance) << i;
    }
  }
}

TEST(LineMatcher, AppliesTheSharedSelectionRule) {
  for (const std::string method : {"brute_force", "mih"}) {
    SCOPED_TRACE(method);
    MatcherOptions o = Method(method);
    o.max_distance = 20;
    auto matcher = CreateLineMatcher(o);
    // Sources at 0, 10 and 100 set bits.
    cv::Mat source;
    cv::vconcat(std::vector<cv::Mat>{Code(0), Code(10), Code(100)}, source);
    matcher->SetSource(source);
    // Target 0: d1 = 2 (to 0), d2 = 8 (to 10): passes the ratio test. Target 1: 5 from both 0 and
    // 10, ambiguous. Target 2: d1 = 25 > max_distance. Target 3: exact twin of source 0, takes it
    // from target 0 (unique_source).
    cv::Mat target;
    cv::vconcat(std::vector<cv::Mat>{Code(2), Code(5), Code(75), Code(0)}, target);
    const std::vector<FeatureMatch> m = matcher->Match(target);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].source, 0);
    EXPECT_EQ(m[0].target, 3);
    EXPECT_EQ(m[0].distance, 0.f);
    // A single source: the missing second neighbour counts as lying at max_distance.
    matcher->SetSource(Code(0));
    const std::vector<FeatureMatch> one = matcher->Match(target);
    ASSERT_EQ(one.size(), 1u);  // d = 0 < 0.8 * 20; targets 0 (2 < 16) and 1 (5 < 16) lose to it
    EXPECT_EQ(one[0].target, 3);
  }
}

TEST(LineMatcher, EmptySidesGiveNoMatchesSilently) {
  for (const std::string method : {"brute_force", "mih"}) {
    auto matcher = CreateLineMatcher(Method(method));
    testing::internal::CaptureStdout();
    matcher->SetSource(cv::Mat(0, 32, CV_8UC1));
    EXPECT_TRUE(matcher->Match(Code(3)).empty()) << method;
    matcher->SetSource(Code(3));
    EXPECT_TRUE(matcher->Match(cv::Mat(0, 32, CV_8UC1)).empty()) << method;
    EXPECT_TRUE(matcher->Match(cv::Mat()).empty()) << method;
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "") << method;  // OpenCV prints on empty input
  }
}

TEST(LineMatcher, RejectsDescriptorsItCannotIndex) {
  auto mih = CreateLineMatcher(Method("mih"));
  try {
    mih->SetSource(cv::Mat(5, 16, CV_8UC1, cv::Scalar(1)));
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "mih SetSource: multi-index hashing needs 32-byte (256-bit) descriptors, got 16"))
        << e.what();
  }
  mih->SetSource(Code(1));
  try {
    mih->Match(cv::Mat(2, 32, CV_32FC1, cv::Scalar(0)));
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "mih Match: binary descriptors must be CV_8UC1")) << e.what();
  }
}

TEST(LineMatcher, OptionErrorsNameTheLineMatcherSection) {
  MatcherOptions o;
  o.ratio = 1.5;
  try {
    CreateLineMatcher(o);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "line_matcher.ratio")) << e.what();
  }
  try {
    CreateLineMatcher(Method("hnsw"));
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "line_matcher.method: unknown value 'hnsw'")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "mih")) << e.what();
  }
  const auto names = RegisteredMatchers();
  EXPECT_NE(std::find(names.begin(), names.end(), "mih"), names.end());
  EXPECT_EQ(CreateLineMatcher(MatcherOptions{})->Name(), "brute_force");  // the default by measurement
}

}  // namespace
}  // namespace mmvo
