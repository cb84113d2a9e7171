// Timing printout of the ORB path (not an assertion beyond sanity): ORB-500 extraction and both
// matchers on the synthetic view pair, averaged over 20 runs.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include "features/synthetic_views.h"
#include "mmvo/core/timing.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/matcher.h"

namespace mmvo {
namespace {

constexpr int kRuns = 20;

TEST(FeaturesBenchmark, OrbExtractionAndMatching) {
  const test::ViewPair views = test::MakeViewPair();
  FeatureExtractor extractor{FeatureOptions{}};
  FrameFeatures first = extractor.Extract(views.first), second;  // warm-up
  std::map<std::string, double> sum, ms;
  for (int i = 0; i < kRuns; ++i) {
    second = extractor.Extract(views.second, &ms);
    for (const auto& [stage, t] : ms) sum[stage] += t;
  }
  std::printf("ORB-%d extraction (cv threads %d), mean of %d runs:\n", second.NumPoints(), cv::getNumThreads(), kRuns);
  for (const auto& [stage, t] : sum) std::printf("  %-16s %7.3f ms\n", stage.c_str(), t / kRuns);

  for (const char* method : {"brute_force", "flann_lsh"}) {
    MatcherOptions options;
    options.method = method;
    auto matcher = CreateMatcher(options);
    double source_ms = 0.0, match_ms = 0.0;
    size_t n = 0;
    for (int i = 0; i < kRuns; ++i) {
      Stopwatch watch;
      matcher->SetSource(first.points[0].descriptors);
      source_ms += watch.ElapsedMs();
      watch.Restart();
      n = matcher->Match(second.points[0].descriptors).size();
      match_ms += watch.ElapsedMs();
    }
    std::printf("%-11s %d x %d: SetSource %.3f ms, Match %.3f ms (%zu matches)\n", method,
                first.points[0].descriptors.rows, second.points[0].descriptors.rows, source_ms / kRuns,
                match_ms / kRuns, n);
    EXPECT_GT(n, 0u);
  }

  // LSH cost against recall: each probe level multiplies the buckets visited per table.
  for (int level : {0, 1, 2}) {
    MatcherOptions options;
    options.method = "flann_lsh";
    options.flann_lsh.multi_probe_level = level;
    auto matcher = CreateMatcher(options);
    matcher->SetSource(first.points[0].descriptors);
    size_t n = 0;
    const Stopwatch watch;
    for (int i = 0; i < kRuns; ++i) n = matcher->Match(second.points[0].descriptors).size();
    std::printf("flann_lsh multi_probe_level %d: Match %.3f ms (%zu matches)\n", level, watch.ElapsedMs() / kRuns, n);
  }
}

// Per-detector detection and description times at 640 x 480 (grid on, as configured by default),
// then orb + gftt + censure together, sequential against parallel. Prints the mean and the minimum
// over the runs: on a shared machine the minimum is the steadier figure.
TEST(FeaturesBenchmark, PointDetectorsSequentialAndParallel) {
  const cv::Mat gray = test::MakeViewPair().second;
  struct Stats {
    std::map<std::string, double> mean, min;
    std::string Show(const std::string& stage) const {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%6.3f (min %6.3f)", mean.at(stage), min.at(stage));
      return buf;
    }
  };
  auto measure = [&](const FeatureOptions& o) {
    FeatureExtractor extractor(o);
    Stats st;
    std::map<std::string, double> ms;
    FrameFeatures f = extractor.Extract(gray);  // warm-up
    for (int i = 0; i < kRuns; ++i) {
      f = extractor.Extract(gray, &ms);
      for (const auto& [stage, t] : ms) {
        st.mean[stage] += t / kRuns;
        st.min[stage] = st.min.count(stage) ? std::min(st.min[stage], t) : t;
      }
    }
    EXPECT_GT(f.NumPoints(), 0);
    return st;
  };
  std::printf("%d runs at 640x480, mean (min) [ms], cv threads %d:\n", kRuns, cv::getNumThreads());
  for (const char* detector : {"orb", "gftt", "censure"}) {
    FeatureOptions o;
    o.detectors = {detector};
    const Stats t = measure(o);
    std::printf("  %-8s images %s  detect %s  describe %s  extraction %s\n", detector, t.Show("images").c_str(),
                t.Show(std::string("detect.") + detector).c_str(), t.Show("describe.rbrief").c_str(),
                t.Show("extraction").c_str());
  }
  FeatureOptions o;
  o.censure.shape = "box";
  o.detectors = {"censure"};
  std::printf("  censure (box shape) detect %s\n", measure(o).Show("detect.censure").c_str());
  o = FeatureOptions{};
  o.detectors = {"orb", "gftt", "censure"};
  for (bool parallel : {false, true}) {
    o.parallel = parallel;
    const Stats t = measure(o);
    std::printf("  orb+gftt+censure %-10s extraction %s\n    detect orb %s gftt %s censure %s, describe %s\n",
                parallel ? "parallel" : "sequential", t.Show("extraction").c_str(), t.Show("detect.orb").c_str(),
                t.Show("detect.gftt").c_str(), t.Show("detect.censure").c_str(), t.Show("describe.rbrief").c_str());
  }
}

}  // namespace
}  // namespace mmvo
