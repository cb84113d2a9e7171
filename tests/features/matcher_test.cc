#include "mmvo/features/matcher.h"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/features2d.hpp>
#include <set>

#include "features/synthetic_views.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/features/extractor.h"

namespace mmvo {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ORB features of the two synthetic views, extracted once for all tests.
struct Views {
  test::ViewPair pair;
  PointFeatures first, second;
};

const Views& TestViews() {
  static const Views views = [] {
    Views v;
    v.pair = test::MakeViewPair();
    FeatureExtractor extractor{FeatureOptions{}};
    v.first = extractor.Extract(v.pair.first).points.at(0);
    v.second = extractor.Extract(v.pair.second).points.at(0);
    return v;
  }();
  return views;
}

MatcherOptions Method(const std::string& method) {
  MatcherOptions o;
  o.method = method;
  return o;
}

std::vector<FeatureMatch> MatchViews(const MatcherOptions& options) {
  const Views& v = TestViews();
  auto matcher = CreateMatcher(options);
  matcher->SetSource(v.first.descriptors);
  return matcher->Match(v.second.descriptors);
}

// A 32-byte descriptor row equal to `base` with its first `flips` bits inverted.
cv::Mat Flipped(const cv::Mat& base, int flips) {
  cv::Mat d = base.clone();
  for (int b = 0; b < flips; ++b) d.at<uint8_t>(0, b / 8) ^= static_cast<uint8_t>(1u << (b % 8));
  return d;
}

cv::Mat RandomDescriptors(int rows, uint64_t seed) {
  cv::Mat d(rows, 32, CV_8UC1);
  cv::RNG(seed).fill(d, cv::RNG::UNIFORM, 0, 256);
  return d;
}

class BothMatchers : public ::testing::TestWithParam<std::string> {};

TEST_P(BothMatchers, MatchesTheWarpedViewPrecisely) {
  const Views& v = TestViews();
  ASSERT_GE(v.first.keypoints.size(), 400u);
  ASSERT_GE(v.second.keypoints.size(), 400u);
  const auto matches = MatchViews(Method(GetParam()));
  const int correct = test::CountCorrect(matches, v.first.keypoints, v.second.keypoints, v.pair.H_second_first);
  const double precision = matches.empty() ? 0.0 : static_cast<double>(correct) / matches.size();
  std::printf("%s: %zu matches, %d correct (3 px), precision %.3f\n", GetParam().c_str(), matches.size(), correct,
              precision);
  // Measured: brute_force 287 of 295 (0.973), flann_lsh 289 of 298 (0.970).
  EXPECT_GE(precision, 0.93);
  EXPECT_GE(correct, 240);
  for (size_t i = 1; i < matches.size(); ++i) EXPECT_LT(matches[i - 1].target, matches[i].target);
}

TEST_P(BothMatchers, LooserRatioGivesMoreMatches) {
  MatcherOptions strict = Method(GetParam()), loose = Method(GetParam());
  strict.ratio = 0.7;
  loose.ratio = 1.0;
  const size_t n_strict = MatchViews(strict).size(), n_loose = MatchViews(loose).size();
  std::printf("%s: ratio 0.7 -> %zu, ratio 1.0 -> %zu matches\n", GetParam().c_str(), n_strict, n_loose);
  // Measured: 260 -> 357 (brute_force), 262 -> 358 (flann_lsh).
  EXPECT_GT(n_loose, n_strict + 60);
}

TEST_P(BothMatchers, MaxDistanceBoundsTheDistances) {
  const Views& v = TestViews();
  MatcherOptions o = Method(GetParam());
  o.max_distance = 30;
  const auto tight = MatchViews(o);
  o.max_distance = 256;
  const auto loose = MatchViews(o);
  EXPECT_LT(tight.size(), loose.size());
  EXPECT_GT(tight.size(), 50u);
  for (const FeatureMatch& m : tight) {
    EXPECT_LE(m.distance, 30.f);
    // The reported distance is the true Hamming distance of the two rows.
    EXPECT_EQ(m.distance,
              cv::norm(v.first.descriptors.row(m.source), v.second.descriptors.row(m.target), cv::NORM_HAMMING));
  }
}

TEST_P(BothMatchers, UniqueSourceKeepsOneTargetPerSource) {
  const Views& v = TestViews();
  // Every target appears twice: without uniqueness both copies match the same source.
  cv::Mat doubled;
  cv::vconcat(v.second.descriptors, v.second.descriptors, doubled);
  const int n = v.second.descriptors.rows;
  MatcherOptions o = Method(GetParam());
  o.ratio = 1.0;
  o.unique_source = false;
  auto matcher = CreateMatcher(o);
  matcher->SetSource(v.first.descriptors);
  const auto all = matcher->Match(doubled);
  std::map<int, int> per_source;
  for (const auto& m : all) ++per_source[m.source];
  int repeated = 0;
  for (const auto& [s, count] : per_source) repeated += count > 1;
  EXPECT_GT(repeated, 100);

  o.unique_source = true;
  matcher = CreateMatcher(o);
  matcher->SetSource(v.first.descriptors);
  const auto unique = matcher->Match(doubled);
  std::set<int> sources;
  for (const auto& m : unique) {
    EXPECT_TRUE(sources.insert(m.source).second) << "source " << m.source << " matched twice";
    EXPECT_LT(m.target, n) << "on a tie the lower target index must win";
  }
  EXPECT_GT(unique.size(), 150u);
}

TEST_P(BothMatchers, EmptyInputsGiveNoMatches) {
  const Views& v = TestViews();
  auto matcher = CreateMatcher(Method(GetParam()));
  EXPECT_TRUE(matcher->Match(v.second.descriptors).empty());  // no SetSource yet
  matcher->SetSource(v.first.descriptors);
  EXPECT_TRUE(matcher->Match(cv::Mat()).empty());
  EXPECT_TRUE(matcher->Match(cv::Mat(0, 32, CV_8UC1)).empty());
  matcher->SetSource(cv::Mat());
  EXPECT_TRUE(matcher->Match(v.second.descriptors).empty());
  matcher->SetSource(cv::Mat(0, 32, CV_8UC1));
  EXPECT_TRUE(matcher->Match(v.second.descriptors).empty());
}

TEST_P(BothMatchers, SingleNeighbourMustBeatRatioTimesMaxDistance) {
  // One source row: no second neighbour, so with ratio 0.8 and max_distance 64 a match needs
  // d < 51.2 bits.
  const cv::Mat source = RandomDescriptors(1, 7);
  cv::Mat target;
  cv::vconcat(std::vector<cv::Mat>{Flipped(source, 0), Flipped(source, 51), Flipped(source, 52)}, target);
  MatcherOptions o = Method(GetParam());
  o.unique_source = false;
  auto matcher = CreateMatcher(o);
  matcher->SetSource(source);
  const auto matches = matcher->Match(target);
  // LSH may miss the far ones altogether, never the exact copy.
  ASSERT_GE(matches.size(), 1u);
  EXPECT_EQ(matches[0].target, 0);
  EXPECT_EQ(matches[0].distance, 0.f);
  for (const auto& m : matches) EXPECT_NE(m.target, 2) << "52 >= 0.8 * 64 must be rejected";
  if (GetParam() == "brute_force") {
    ASSERT_EQ(matches.size(), 2u);
    EXPECT_EQ(matches[1].target, 1);
    EXPECT_EQ(matches[1].distance, 51.f);
  }
}

TEST_P(BothMatchers, RejectsWrongDescriptorTypes) {
  auto matcher = CreateMatcher(Method(GetParam()));
  try {
    matcher->SetSource(cv::Mat(10, 8, CV_32FC1, cv::Scalar(0)));
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "CV_8UC1")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "CV_32FC1")) << e.what();
  }
  matcher->SetSource(RandomDescriptors(10, 1));
  try {
    matcher->Match(cv::Mat(10, 16, CV_8UC1, cv::Scalar(0)));
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(Contains(e.what(), "16 bytes, source descriptors 32")) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, BothMatchers, ::testing::Values("brute_force", "flann_lsh"),
                         [](const auto& info) { return info.param; });

TEST(BruteForceMatcher, RatioTestIsStrict) {
  // Source rows at distance 10 and 20 from the target: passes for ratio > 0.5 only.
  const cv::Mat base = RandomDescriptors(1, 3);
  cv::Mat source;
  cv::vconcat(Flipped(base, 10), Flipped(base, 20), source);
  for (const auto& [ratio, expected] : std::vector<std::pair<double, size_t>>{{0.5, 0}, {0.51, 1}}) {
    MatcherOptions o;
    o.ratio = ratio;
    auto matcher = CreateMatcher(o);
    matcher->SetSource(source);
    const auto matches = matcher->Match(base);
    ASSERT_EQ(matches.size(), expected) << "ratio " << ratio;
    if (expected) {
      EXPECT_EQ(matches[0].source, 0);
      EXPECT_EQ(matches[0].distance, 10.f);
    }
  }
  // Two equally near sources are ambiguous even at ratio 1.
  cv::vconcat(Flipped(base, 10), Flipped(base, 10), source);
  MatcherOptions o;
  o.ratio = 1.0;
  auto matcher = CreateMatcher(o);
  matcher->SetSource(source);
  EXPECT_TRUE(matcher->Match(base).empty());
}

TEST(BruteForceMatcher, AgreesWithOpenCvKnn) {
  const Views& v = TestViews();
  MatcherOptions o;
  o.ratio = 1.0;
  o.max_distance = 256;
  o.unique_source = false;
  const auto ours = MatchViews(o);
  cv::BFMatcher bf(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(v.second.descriptors, v.first.descriptors, knn, 2);
  size_t expected = 0;
  std::map<int, float> best;
  for (const auto& k : knn) {
    if (k.size() == 2 && k[0].distance < k[1].distance) {
      ++expected;
      best[k[0].queryIdx] = k[0].distance;
    }
  }
  ASSERT_EQ(ours.size(), expected);
  for (const auto& m : ours) EXPECT_EQ(m.distance, best.at(m.target));
}

// The exact search has a path for 32-byte rows (two targets per pass) and one for any width; both
// must give the nearest source and a match exactly when it is strictly nearer than the second,
// whatever the parity of the target count. Near copies and exact ties are mixed in.
TEST(BruteForceMatcher, EveryRowWidthAndTargetCountGivesTheExactNearest) {
  MatcherOptions o;
  o.ratio = 1.0;
  o.max_distance = 1 << 20;
  o.unique_source = false;
  for (const int width : {32, 8, 16, 20, 33, 64}) {
    for (const int targets : {1, 2, 7, 8}) {
      for (const int sources : {2, 3, 9}) {
        cv::Mat source(sources, width, CV_8UC1), target(targets, width, CV_8UC1);
        cv::RNG rng(static_cast<uint64_t>(1000 * width + 10 * targets + sources));
        rng.fill(source, cv::RNG::UNIFORM, 0, 256);
        rng.fill(target, cv::RNG::UNIFORM, 0, 256);
        for (int t = 0; t < targets; t += 2) {  // a near copy of some source
          source.row(t % sources).copyTo(target.row(t));
          target.at<uint8_t>(t, width - 1) ^= 0x5;
        }
        if (targets > 1) source.row(0).copyTo(source.row(1)), source.row(0).copyTo(target.row(1));  // a tie
        auto matcher = CreateMatcher(o);
        matcher->SetSource(source);
        std::map<int, FeatureMatch> got;
        for (const FeatureMatch& m : matcher->Match(target)) got[m.target] = m;
        for (int t = 0; t < targets; ++t) {
          int best = -1;
          double d1 = 1e9, d2 = 1e9;
          for (int s = 0; s < sources; ++s) {
            const double d = cv::norm(target.row(t), source.row(s), cv::NORM_HAMMING);
            if (d < d1) {
              d2 = d1;
              d1 = d;
              best = s;
            } else if (d < d2) {
              d2 = d;
            }
          }
          const std::string where = "width " + std::to_string(width) + ", " + std::to_string(targets) + " targets, " +
                                    std::to_string(sources) + " sources, target " + std::to_string(t);
          if (d1 < d2) {
            ASSERT_TRUE(got.count(t)) << where;
            EXPECT_EQ(got[t].source, best) << where;
            EXPECT_EQ(got[t].distance, static_cast<float>(d1)) << where;
          } else {
            EXPECT_FALSE(got.count(t)) << where << ": a tie is no match";
          }
        }
      }
    }
  }
}

TEST(FlannLshMatcher, SameSeedSameMatches) {
  const auto a = MatchViews(Method("flann_lsh")), b = MatchViews(Method("flann_lsh"));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].source, b[i].source);
    EXPECT_EQ(a[i].target, b[i].target);
  }
}

TEST(MatcherOptions, UnknownMethodListsTheRegisteredOnes) {
  EXPECT_EQ(RegisteredMatchers(), (std::vector<std::string>{"brute_force", "flann_lsh", "mih"}));
  try {
    CreateMatcher(Method("hnsw"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "method")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "'hnsw'")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "brute_force, flann_lsh, mih")) << e.what();
  }
}

TEST(MatcherOptions, RangesNameTheKey) {
  MatcherOptions o;
  o.ratio = 0.0;
  try {
    o.Validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "matcher.ratio: must be")) << e.what();
  }
  MatcherOptions y;
  try {
    ApplyYamlText("matcher:\n  method: flann_lsh\n  flann_lsh:\n    key_size: 40\n", "p.yaml", VisitOf(&y), "matcher");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "p.yaml")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "matcher.flann_lsh.key_size")) << e.what();
  }
  ApplyYamlText("matcher:\n  method: flann_lsh\n  ratio: 0.7\n  flann_lsh: {table_number: 6}\n", "p.yaml", VisitOf(&y),
                "matcher");
  y.Validate();
  EXPECT_EQ(y.method, "flann_lsh");
  EXPECT_DOUBLE_EQ(y.ratio, 0.7);
  EXPECT_EQ(y.flann_lsh.table_number, 6);
  EXPECT_EQ(y.flann_lsh.key_size, 20);
}

}  // namespace
}  // namespace mmvo
