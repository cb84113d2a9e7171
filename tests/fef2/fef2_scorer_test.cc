#include "mmvo/fef2/fef2_scorer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "fef2/test_frames.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/core/timing.h"
#include "mmvo/fef2/iacc.h"
#include "mmvo/tracking/scoring.h"

namespace mmvo {
namespace {

using test::Kl;
using test::Kp;
using test::Lines;
using test::Points;

TEST(Fef2Selection, KeepsHalfButAtLeastTheMinimum) {
  const Fef2Options o;                // 50 %, at least 100
  EXPECT_EQ(KeepCount(80, o), 80);    // fewer than 100: all
  EXPECT_EQ(KeepCount(150, o), 100);  // 75 < 100
  EXPECT_EQ(KeepCount(400, o), 200);
  EXPECT_EQ(KeepCount(0, o), 0);
  Fef2Options p;
  p.keep_min = 0;
  EXPECT_EQ(KeepCount(5, p), 3);  // 2.5 rounded up
}

TEST(Fef2Selection, BestFirstAndTiesKeepTheirOrder) {
  std::vector<ScoredMatch> in;
  for (int i = 0; i < 150; ++i) in.push_back({0, FeatureMatch{i, i, 0.f}, static_cast<double>(i % 50)});
  const auto out = SelectBest(in, Fef2Options{});
  ASSERT_EQ(out.size(), 100u);
  EXPECT_EQ(out[0].match.source, 49);  // score 49, first of its ties
  EXPECT_EQ(out[1].match.source, 99);
  EXPECT_EQ(out[2].match.source, 149);
  for (size_t i = 1; i < out.size(); ++i) EXPECT_GE(out[i - 1].score, out[i].score);
  EXPECT_DOUBLE_EQ(out.back().score, 16.0);  // 150 entries, 3 per score: the best 100 reach 16
}

// Scorer over `n` oFAST matches without lines: selection only.
int SelectedOf(int n) {
  FrameFeatures f;
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < n; ++i)
    kps.push_back(Kp(static_cast<float>(i % 40) * 16 + 3, static_cast<float>(i / 40) * 16 + 3));
  f.points.push_back(Points("orb", kps));
  FrameMatches m;
  m.points.resize(1);
  for (int i = 0; i < n; ++i) m.points[0].push_back({i, i, 0.f});
  ScoringOptions so;
  so.method = "fef2";
  auto scorer = CreateScorer(so, 640, 480);
  ScoringReport r;
  const auto out = scorer->Score(f, f, m, &r);
  EXPECT_EQ(r.input_matches, n);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_EQ(r.selected, static_cast<int>(out.size()));
  return static_cast<int>(out.size());
}

TEST(Fef2Scorer, SelectionThroughTheScorer) {
  EXPECT_EQ(SelectedOf(80), 80);
  EXPECT_EQ(SelectedOf(150), 100);
  EXPECT_EQ(SelectedOf(400), 200);
}

// Source: baselines L0 (y = 100) and L1 (y = 300), L3 (y = 400, no points) and a short L2 that
// is dropped (shortest 25 % of 4). Target: everything shifted by (10, 20). oFAST #3 on L0 is
// matched onto L1's cluster: an outlier.
struct Pair {
  FrameFeatures source, target;
  FrameMatches matches;
};

Pair HandPair() {
  Pair p;
  p.source.lines.push_back(
      Lines({Kl(100, 100, 300, 100), Kl(100, 300, 300, 300), Kl(500, 50, 510, 50), Kl(400, 400, 550, 400)}));
  p.source.points.push_back(
      Points("orb", {Kp(120, 100, 5), Kp(160, 101, 4), Kp(200, 99, 3), Kp(240, 100, 2), Kp(120, 300, 5),
                     Kp(160, 300, 4), Kp(200, 300, 3), Kp(50, 450, 8), Kp(600, 200, 1)}));
  p.source.points.push_back(Points("gftt", {Kp(121, 101, 2), Kp(400, 250, 1)}));
  p.source.points.push_back(Points("censure", {Kp(161, 100, 1)}));
  p.target = p.source;
  for (auto& set : p.target.points)
    for (auto& k : set.keypoints) k.pt += cv::Point2f(10, 20);
  for (auto& k : p.target.lines[0].keylines) {
    k.startPointX += 10;
    k.endPointX += 10;
    k.startPointY += 20;
    k.endPointY += 20;
  }
  p.matches.points.resize(3);
  for (size_t s = 0; s < 3; ++s) {
    for (size_t i = 0; i < p.source.points[s].keypoints.size(); ++i) {
      p.matches.points[s].push_back({static_cast<int>(i), static_cast<int>(i), 10.f});
    }
  }
  p.matches.points[0][3].target = 5;  // (240, 100) -> (170, 320): into L1's cluster
  p.matches.lines = {{{0, 0, 5.f}, {1, 1, 5.f}, {2, 2, 5.f}, {3, 3, 5.f}}};
  return p;
}

TEST(Fef2Scorer, EndToEndThroughTheRegistry) {
  EXPECT_NE(std::find(RegisteredScorers().begin(), RegisteredScorers().end(), "fef2"), RegisteredScorers().end());
  ScoringOptions so;
  so.method = "fef2";
  auto scorer = CreateScorer(so, 640, 480);
  ASSERT_EQ(scorer->Name(), "fef2");
  const Pair p = HandPair();
  ScoringReport r;
  const auto out = scorer->Score(p.source, p.target, p.matches, &r);
  EXPECT_EQ(r.input_matches, 12);
  EXPECT_EQ(r.rejected, 1);
  EXPECT_EQ(r.selected, 11);  // fewer than keep_min: all survivors
  ASSERT_EQ(out.size(), 11u);
  for (const auto& sm : out) EXPECT_FALSE(sm.set == 0 && sm.match.source == 3) << "the outlier survived";

  const auto& d = static_cast<const Fef2Scorer&>(*scorer).last_details();
  EXPECT_EQ(d.source_clusters, 3);
  EXPECT_EQ(d.target_clusters, 3);
  EXPECT_EQ(d.corresponding_clusters, 3);  // L3 has only its baseline, matched
  EXPECT_EQ(d.agreed, 8);                  // L0: orb 0-2, gftt 0, censure 0; L1: orb 4-6
  EXPECT_EQ(d.unjudged, 3);                // orb 7, 8 and gftt 1 lie outside every cluster

  // S_f = 2 S_IACC(target) in agreeing clusters, S_IACC(target) outside; best first.
  const auto iacc = ComputeIaccScores(p.target, 640, 480, Fef2Options{});
  for (size_t i = 0; i < out.size(); ++i) {
    const auto& sm = out[i];
    const bool outside = (sm.set == 0 && sm.match.source >= 7) || (sm.set == 1 && sm.match.source == 1);
    EXPECT_NEAR(sm.score, (outside ? 1.0 : 2.0) * iacc[sm.set][sm.match.target], 1e-9) << i;
    if (i > 0) {
      EXPECT_GE(out[i - 1].score, sm.score);
    }
  }
  // oFAST responses are normalised by 8 (the feature at (50, 450)). Target cell (8, 6) holds oFAST
  // #1 (r~ 4/8) and the CenSurE feature (r~ 1): S = 4 * 0.5 + 2 * 1 = 4, confirmed: 8, the best.
  // Cell (6, 6): oFAST #0 (5/8) and GFTT #0 (1): S = 2.5 + 1 = 3.5 -> 7.
  EXPECT_NEAR(out[0].score, 8.0, 1e-9);
  EXPECT_EQ(out[0].set, 0);
  EXPECT_EQ(out[0].match.source, 1);
  EXPECT_NEAR(out[1].score, 8.0, 1e-9);  // the CenSurE feature of the same cell
  EXPECT_EQ(out[1].set, 2);
  EXPECT_NEAR(out[2].score, 7.0, 1e-9);
  EXPECT_EQ(out[2].set, 0);
  EXPECT_EQ(out[2].match.source, 0);
}

TEST(Fef2Scorer, WithoutLineClustersNothingIsRejected) {
  ScoringOptions so;
  so.method = "fef2";
  so.fef2.use_line_clusters = false;
  auto scorer = CreateScorer(so, 640, 480);
  const Pair p = HandPair();
  ScoringReport r;
  const auto out = scorer->Score(p.source, p.target, p.matches, &r);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_EQ(r.selected, 12);
  // S_IACC only: 4 for oFAST #1's cell (first of the ties with oFAST #7 alone, r~ 1, in its cell).
  EXPECT_NEAR(out[0].score, 4.0, 1e-9);
  EXPECT_EQ(out[0].match.source, 1);
  EXPECT_NEAR(out[1].score, 4.0, 1e-9);
  EXPECT_EQ(out[1].match.source, 7);
}

// `sampling`: every match the clusters did not reject comes out, best first, and the best share
// (>= keep_min) is announced as PnP-RANSAC's sampling pool; `subset` hands over only that share.
// Scores spread over cells so that the ranking is not all ties.
FrameFeatures SpreadFrame(int n) {
  FrameFeatures f;
  std::vector<cv::KeyPoint> orb, censure;
  for (int i = 0; i < n; ++i) {
    const float x = static_cast<float>(i % 40) * 16 + 3, y = static_cast<float>(i / 40) * 16 + 3;
    orb.push_back(Kp(x, y, 1.f + static_cast<float>((i * 37) % 101)));
    if (i % 3 == 0) censure.push_back(Kp(x + 2, y + 2, 1.f + static_cast<float>((i * 11) % 13)));
  }
  f.points.push_back(Points("orb", orb));
  f.points.push_back(Points("censure", censure));
  return f;
}

TEST(Fef2Scorer, SamplingKeepsEveryMatchAndAnnouncesTheBestShare) {
  const FrameFeatures f = SpreadFrame(400);
  FrameMatches m;
  m.points.resize(2);
  for (int i = 0; i < 400; ++i) m.points[0].push_back({i, i, 0.f});
  for (int i = 0; i < static_cast<int>(f.points[1].keypoints.size()); ++i) m.points[1].push_back({i, i, 0.f});
  const int n = m.NumPoints();  // 400 + 134
  Fef2Options subset, sampling;
  subset.selection = "subset";
  sampling.selection = "sampling";
  ScoringReport rs, rp;
  const auto best = Fef2Scorer(subset, 640, 480).Score(f, f, m, &rs);
  const auto all = Fef2Scorer(sampling, 640, 480).Score(f, f, m, &rp);
  EXPECT_EQ(rs.selected, KeepCount(n, subset));
  EXPECT_EQ(rs.sample_first, 0);  // subset: RANSAC samples from everything it gets
  ASSERT_EQ(static_cast<int>(best.size()), (n + 1) / 2);
  EXPECT_EQ(rp.selected, n);
  EXPECT_EQ(rp.sample_first, KeepCount(n, sampling));
  EXPECT_EQ(rp.sample_first, static_cast<int>(best.size()));
  ASSERT_EQ(static_cast<int>(all.size()), n);
  for (size_t i = 1; i < all.size(); ++i) EXPECT_GE(all[i - 1].score, all[i].score) << i;
  // The sampling pool is exactly the subset, in the same order.
  for (size_t i = 0; i < best.size(); ++i) {
    EXPECT_EQ(all[i].set, best[i].set) << i;
    EXPECT_EQ(all[i].match.source, best[i].match.source) << i;
    EXPECT_DOUBLE_EQ(all[i].score, best[i].score) << i;
  }
  EXPECT_GT(all.front().score, all.back().score) << "the scene must rank, not tie";

  // With a cluster rejection (HandPair's outlier), sampling returns the survivors, not the input.
  const Pair p = HandPair();
  ScoringReport r;
  const auto kept = Fef2Scorer(sampling, 640, 480).Score(p.source, p.target, p.matches, &r);
  EXPECT_EQ(r.rejected, 1);
  EXPECT_EQ(kept.size(), 11u);
  EXPECT_EQ(r.sample_first, 11);  // fewer than keep_min: the whole survivor set is the pool
}

TEST(Fef2Scorer, RankByChoosesWhoseIaccScoreCounts) {
  // One oFAST feature; in the target a CenSurE feature shares its cell: S_IACC 4 (source), 6
  // (target).
  FrameFeatures source, target;
  source.points.push_back(Points("orb", {Kp(50, 50)}));
  source.points.push_back(Points("censure", {}));
  target.points.push_back(Points("orb", {Kp(52, 51)}));
  target.points.push_back(Points("censure", {Kp(55, 55)}));
  FrameMatches m;
  m.points = {{{0, 0, 0.f}}, {}};
  Fef2Options o;
  ScoringReport r;
  EXPECT_NEAR(Fef2Scorer(o, 640, 480).Score(source, target, m, &r).at(0).score, 6.0, 1e-9);
  o.rank_by = "source";
  EXPECT_NEAR(Fef2Scorer(o, 640, 480).Score(source, target, m, &r).at(0).score, 4.0, 1e-9);
}

TEST(Fef2Options, ValidationNamesTheKey) {
  auto message = [](const Fef2Options& o) {
    try {
      o.ValidateFor(640, 480);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Fef2Options o;
  o.grid_cols = 0;
  EXPECT_NE(message(o).find("tracker.scoring.fef2.grid_cols"), std::string::npos) << message(o);
  o = Fef2Options{};
  o.grid_rows = 600;  // more rows than the image height 480
  EXPECT_NE(message(o).find("tracker.scoring.fef2.grid_rows"), std::string::npos) << message(o);
  EXPECT_NE(message(o).find("480"), std::string::npos) << message(o);
  o = Fef2Options{};
  o.rank_by = "best";
  EXPECT_NE(message(o).find("tracker.scoring.fef2.rank_by"), std::string::npos) << message(o);
  o = Fef2Options{};
  o.keep_share = 0.0;
  EXPECT_NE(message(o).find("tracker.scoring.fef2.keep_share"), std::string::npos) << message(o);
  o = Fef2Options{};
  o.baseline_drop_shortest = 1.5;
  EXPECT_NE(message(o).find("tracker.scoring.fef2.baseline_drop_shortest"), std::string::npos) << message(o);
  EXPECT_EQ(message(Fef2Options{}), "no error");

  ScoringOptions so;
  so.method = "fef2";
  so.fef2.size_min_orb = 0;
  EXPECT_THROW(CreateScorer(so, 640, 480), ConfigError);
}

TEST(Fef2Options, YamlErrorsNameFileAndKey) {
  ScoringOptions so;
  try {
    ApplyYamlText("method: fef2\nfef2:\n  keep_min: -3\n", "scoring.yaml", VisitOf(&so));
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scoring.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fef2.keep_min"), std::string::npos) << e.what();
  }
  ApplyYamlText("method: fef2\nfef2:\n  keep_min: 50\n  rank_by: source\n", "scoring.yaml", VisitOf(&so));
  EXPECT_EQ(so.fef2.keep_min, 50);
  EXPECT_EQ(so.fef2.rank_by, "source");
}

// 1500 points (3 x 500) and 150 lines per frame, every point matched, every line matched.
TEST(Fef2Scorer, TimingFor1500PointsAnd150Lines) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(0.f, 639.f), uy(0.f, 479.f), ur(0.01f, 1.f), ulen(20.f, 200.f),
      uang(0.f, 6.283f), uw(1.f, 3.f);
  Pair p;
  const char* names[] = {"orb", "gftt", "censure"};
  for (const char* name : names) {
    std::vector<cv::KeyPoint> kps;
    for (int i = 0; i < 500; ++i) {
      const float r = ur(rng);  // one draw per statement: the same key points with every compiler
      const float y = uy(rng);
      kps.push_back(Kp(ux(rng), y, r, 7.f));
    }
    p.source.points.push_back(Points(name, kps));
  }
  std::vector<cv::line_descriptor::KeyLine> kls;
  std::vector<float> widths;
  for (int i = 0; i < 150; ++i) {
    const float x = ux(rng), y = uy(rng), l = ulen(rng), a = uang(rng);
    kls.push_back(Kl(x, y, x + l * std::cos(a), y + l * std::sin(a)));
    widths.push_back(uw(rng));
  }
  p.source.lines.push_back(Lines(kls));
  p.source.lines[0].widths_px = widths;
  p.target = p.source;
  for (auto& set : p.target.points)
    for (auto& k : set.keypoints) k.pt += cv::Point2f(3, 2);
  for (auto& k : p.target.lines[0].keylines) {
    k.startPointX += 3;
    k.endPointX += 3;
    k.startPointY += 2;
    k.endPointY += 2;
  }
  p.matches.points.resize(3);
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 500; ++i) p.matches.points[s].push_back({i, (i % 25 == 0) ? (i + 250) % 500 : i, 0.f});
  }
  p.matches.lines.resize(1);
  for (int i = 0; i < 150; ++i) p.matches.lines[0].push_back({i, i, 0.f});

  Fef2Scorer scorer{Fef2Options{}, 640, 480};
  ScoringReport r;
  std::vector<double> ms;
  for (int rep = 0; rep < 30; ++rep) {
    Stopwatch sw;
    const auto out = scorer.Score(p.source, p.target, p.matches, &r);
    ms.push_back(sw.ElapsedMs());
    ASSERT_EQ(static_cast<int>(out.size()), r.selected);
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  std::printf(
      "FEF2 timing, 1500 points + 150 lines: median %.3f ms, min %.3f ms, max %.3f ms "
      "(input %d, rejected %d, selected %d)\n",
      median, ms.front(), ms.back(), r.input_matches, r.rejected, r.selected);
  RecordProperty("median_ms", std::to_string(median));
  EXPECT_EQ(r.input_matches, 1500);
  EXPECT_GT(r.rejected, 0);  // some of the 60 displaced matches land outside their cluster
  EXPECT_EQ(r.selected, (1500 - r.rejected + 1) / 2);
  // Target < 2 ms: printed, not asserted (speed is the benchmarks' to measure, docs/BENCHMARKS.md).
}

}  // namespace
}  // namespace mmvo
