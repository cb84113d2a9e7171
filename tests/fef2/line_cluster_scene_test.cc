// FEF²'s line clusters (IRCC, SPEC §5) in the default configuration, on a rendered scene: point
// matches planted to contradict their line cluster's correspondence (a member of a source cluster
// re-targeted into a different target cluster, as a repeated texture along another edge would do)
// are rejected by the clusters — and by nothing else in the scoring stage. If the default
// configuration stops using the clusters, this test fails; an accuracy bound would not see it (on
// sequences FEF² moves RPE by a few per cent at most).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <tuple>

#include "mmvo/features/extractor.h"
#include "mmvo/features/line_matcher.h"
#include "mmvo/features/matcher.h"
#include "mmvo/fef2/ircc.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/scoring.h"

namespace mmvo {
namespace {

struct Scene {
  FrameFeatures source, target;
  FrameMatches matches;
  std::set<std::pair<int, int>> planted;  // (set, match index) of the planted contradictions
  int true_matches = 0;
};

cv::Mat Gray(const RgbdFrame& f) {
  cv::Mat g;
  cv::cvtColor(f.color, g, cv::COLOR_BGR2GRAY);
  return g;
}

// Frames 0 and 6 of the rendered hand-held sequence, the default configuration's features and
// matches; matches are checked against the renderer's poses and depth (3 px), the wrong ones
// dropped so that only the planted ones contradict; then every second true member match of each
// corresponding cluster (few enough to keep the correspondence) is re-targeted to a point of
// another target cluster at least 30 px from the true position, as long as its cluster keeps its
// correspondence.
Scene MakeScene(const PipelineConfig& config) {
  SyntheticOptions o;
  o.frames = 7;
  SyntheticSequence seq(o);
  std::vector<RgbdFrame> frames(7);
  for (auto& f : frames) EXPECT_EQ(seq.Next(&f).status, ReadStatus::kOk);
  const PinholeCamera& cam = seq.camera();
  const Isometry3 T_t_s = seq.GroundTruth()[6].T_world_cam.inverse() * seq.GroundTruth()[0].T_world_cam;

  FeatureExtractor extractor(config.tracker.features);
  Scene s;
  s.source = extractor.Extract(Gray(frames[0]));
  s.target = extractor.Extract(Gray(frames[6]));
  s.matches.points.resize(s.source.points.size());
  for (size_t k = 0; k < s.source.points.size(); ++k) {
    auto matcher = CreateMatcher(config.tracker.matcher);
    matcher->SetSource(s.source.points[k].descriptors);
    for (const FeatureMatch& m : matcher->Match(s.target.points[k].descriptors)) {
      const cv::Point2f ps = s.source.points[k].keypoints[m.source].pt;
      const double z = frames[0].DepthAt(static_cast<int>(ps.x + 0.5f), static_cast<int>(ps.y + 0.5f));
      if (z <= 0) continue;
      Vec2 px;
      if (!cam.Project(T_t_s * cam.BackProject(Vec2(ps.x, ps.y), z), &px)) continue;
      const cv::Point2f pt = s.target.points[k].keypoints[m.target].pt;
      if ((px - Vec2(pt.x, pt.y)).norm() < 3.0) s.matches.points[k].push_back(m);
    }
  }
  s.matches.lines.resize(s.source.lines.size());
  for (size_t l = 0; l < s.source.lines.size(); ++l) {
    auto matcher = CreateLineMatcher(config.tracker.line_matcher);
    matcher->SetSource(s.source.lines[l].descriptors);
    s.matches.lines[l] = matcher->Match(s.target.lines[l].descriptors);
  }
  s.true_matches = s.matches.NumPoints();

  const LineClusters sc = BuildLineClusters(s.source, config.tracker.scoring.fef2);
  const LineClusters tc = BuildLineClusters(s.target, config.tracker.scoring.fef2);
  const std::vector<int> corr = CorrespondClusters(sc, tc, s.matches, config.tracker.scoring.fef2);
  struct Plant {
    size_t cluster;
    int original_target;
  };
  std::map<std::pair<int, int>, Plant> plants;
  for (size_t c = 0; c < sc.clusters.size(); ++c) {
    if (corr[c] < 0) continue;
    int seen = 0;
    for (const PointRef& member : sc.clusters[c].members) {
      auto& list = s.matches.points[member.set];
      for (size_t i = 0; i < list.size(); ++i) {
        if (list[i].source != member.index || s.planted.count({member.set, static_cast<int>(i)})) continue;
        if (++seen % 2 != 0) continue;
        // Only points in a single source cluster: their verdict depends on this cluster alone.
        if (sc.of_point[member.set][member.index].size() != 1) continue;
        const cv::Point2f truth = s.target.points[member.set].keypoints[list[i].target].pt;
        for (size_t t = 0; t < tc.clusters.size(); ++t) {
          if (static_cast<int>(t) == corr[c]) continue;
          bool planted = false;
          for (const PointRef& other : tc.clusters[t].members) {
            const auto& in = tc.of_point[other.set][other.index];
            if (other.set != member.set || std::count(in.begin(), in.end(), corr[c])) continue;
            const cv::Point2f p = s.target.points[other.set].keypoints[other.index].pt;
            if (cv::norm(p - truth) < 30.0) continue;
            plants[{member.set, static_cast<int>(i)}] = {c, list[i].target};
            list[i].target = other.index;
            s.planted.insert({member.set, static_cast<int>(i)});
            planted = true;
            break;
          }
          if (planted) break;
        }
      }
    }
  }
  // A contradiction needs an established correspondence to contradict: plants that cost their
  // cluster its correspondence (too few true members left) are put back.
  const std::vector<int> after = CorrespondClusters(sc, tc, s.matches, config.tracker.scoring.fef2);
  for (const auto& [ref, plant] : plants) {
    if (after[plant.cluster] == corr[plant.cluster]) continue;
    s.matches.points[ref.first][ref.second].target = plant.original_target;
    s.planted.erase(ref);
  }
  return s;
}

// How many planted and how many true matches the scorer dropped.
std::pair<int, int> Rejected(const Scene& s, const ScoringOptions& scoring) {
  auto scorer = CreateScorer(scoring, 640, 480);
  ScoringReport report;
  std::set<std::tuple<int, int, int>> kept;  // (set, source, target) of the survivors
  for (const ScoredMatch& m : scorer->Score(s.source, s.target, s.matches, &report)) {
    kept.insert({m.set, m.match.source, m.match.target});
  }
  int planted = 0, truth = 0;
  for (size_t k = 0; k < s.matches.points.size(); ++k) {
    for (size_t i = 0; i < s.matches.points[k].size(); ++i) {
      const FeatureMatch& m = s.matches.points[k][i];
      const bool dropped = !kept.count({static_cast<int>(k), m.source, m.target});
      if (!dropped) continue;
      (s.planted.count({static_cast<int>(k), static_cast<int>(i)}) ? planted : truth) += 1;
    }
  }
  EXPECT_EQ(report.rejected, planted + truth);
  return {planted, truth};
}

TEST(LineClustersOfTheDefaultConfiguration, RejectPlantedContradictionsAndKeepTheTruth) {
  const PipelineConfig config = LoadPipelineConfig(kDefaultConfigName);
  const Scene s = MakeScene(config);
  const int planted = static_cast<int>(s.planted.size());
  ASSERT_GE(planted, 20) << "the scene must plant enough contradictions to measure";
  const auto [planted_dropped, true_dropped] = Rejected(s, config.tracker.scoring);
  std::printf("%d true matches, %d planted contradictions: %d planted and %d true dropped\n", s.true_matches - planted,
              planted, planted_dropped, true_dropped);
  EXPECT_GE(planted_dropped, 0.9 * planted) << "the default configuration's line clusters must reject them";
  EXPECT_LE(true_dropped, 0.05 * (s.true_matches - planted));

  // Without the clusters the scoring stage rejects nothing: only the clusters see these outliers.
  ScoringOptions off = config.tracker.scoring;
  off.fef2.use_line_clusters = false;
  EXPECT_EQ(Rejected(s, off), std::make_pair(0, 0));
}

}  // namespace
}  // namespace mmvo
