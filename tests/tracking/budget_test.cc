// The time budget in the tracker, on a rendered hand-held sequence: a budget that never binds
// changes nothing; a tight one (nominal clock) drops detectors and features, tracks every frame,
// stays accurate and is deterministic; the report says what ran.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mmvo/eval/evaluate.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

constexpr int kFrames = 90;

// Rendered once for every test of this file.
const std::vector<RgbdFrame>& Frames(const SyntheticSequence** seq_out = nullptr) {
  static SyntheticOptions o = [] {
    SyntheticOptions x;
    x.frames = kFrames;
    return x;
  }();
  static SyntheticSequence seq(o);
  static const std::vector<RgbdFrame> frames = [] {
    std::vector<RgbdFrame> v;
    RgbdFrame f;
    while (seq.Next(&f).status == ReadStatus::kOk) {
      RgbdFrame copy = f;  // the sequence reuses its image buffers
      copy.color = f.color.clone();
      copy.depth_raw = f.depth_raw.clone();
      v.push_back(copy);
    }
    return v;
  }();
  if (seq_out) *seq_out = &seq;
  return frames;
}

std::vector<FrameResult> TrackAll(const TrackerOptions& options) {
  const SyntheticSequence* seq = nullptr;
  const std::vector<RgbdFrame>& frames = Frames(&seq);
  Tracker tracker(options, seq->camera());
  std::vector<FrameResult> out;
  for (const RgbdFrame& f : frames) out.push_back(tracker.Track(f));
  return out;
}

double Ate(const std::vector<FrameResult>& r) {
  const SyntheticSequence* seq = nullptr;
  Frames(&seq);
  Trajectory est;
  for (const auto& f : r) {
    if (f.HasPose()) est.push_back({f.timestamp_s, f.T_origin_cam});
  }
  return EvaluateTrajectory(seq->GroundTruth(), SingleOrigin(est), EvalOptions{}).ate_m.rmse;
}

TEST(TrackerBudget, BudgetThatNeverBindsChangesNothing) {
  TrackerOptions off = LoadPipelineConfig("full").tracker;
  TrackerOptions ample = off;
  ample.budget_ms = 1000.0;
  ample.budget.clock = "nominal";
  const std::vector<FrameResult> a = TrackAll(off), b = TrackAll(ample);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(a[k].T_origin_cam.matrix() == b[k].T_origin_cam.matrix()) << "frame " << k;
    EXPECT_EQ(a[k].stages_run, b[k].stages_run);
    EXPECT_EQ(a[k].budget_ms, 0.0);
  }
  EXPECT_EQ(b.back().budget_ms, 1000.0);
  EXPECT_EQ(a.back().stages_run, (std::vector<std::string>{"orb", "gftt", "censure", "lsd"}));
}

TEST(TrackerBudget, TightBudgetDropsStagesTracksEveryFrameAndIsDeterministic) {
  TrackerOptions full = LoadPipelineConfig("full").tracker;
  TrackerOptions tight = full;
  tight.budget_ms = 16.0;  // nominal: orb + gftt with 8 ms of tracking fit 0.9 x 16 ms, censure and lines do not
  tight.budget.clock = "nominal";
  const std::vector<FrameResult> base = TrackAll(full), r1 = TrackAll(tight), r2 = TrackAll(tight);
  int tracked = 0, censure = 0, gftt = 0;
  for (size_t k = 0; k < r1.size(); ++k) {
    EXPECT_TRUE(r1[k].T_origin_cam.matrix() == r2[k].T_origin_cam.matrix()) << "frame " << k;
    EXPECT_EQ(r1[k].stages_run, r2[k].stages_run);
    tracked += r1[k].state == TrackingState::kTracking ? 1 : 0;
    for (const auto& s : r1[k].stages_run) censure += s == "censure" ? 1 : 0;
    for (const auto& s : r1[k].stages_run) gftt += s == "gftt" ? 1 : 0;
    EXPECT_EQ(r1[k].stages_run.front(), "orb");
  }
  EXPECT_EQ(tracked, kFrames);
  EXPECT_LT(censure, kFrames / 2) << "censure should run only in warm-up, recovery and probes";
  EXPECT_EQ(gftt, kFrames) << "GFTT is worth its cost here";
  const double ate_full = Ate(base), ate_tight = Ate(r1);
  std::printf("ATE full %.5f m, under a 16 ms budget %.5f m; censure ran on %d of %d frames\n", ate_full, ate_tight,
              censure, kFrames);
  EXPECT_LT(ate_tight, 2.0 * ate_full + 0.001);
}

TEST(TrackerBudget, PerDetectorUsefulnessIsReported) {
  TrackerOptions full = LoadPipelineConfig("full").tracker;
  const std::vector<FrameResult> r = TrackAll(full);
  int orb = 0, lines = 0;
  for (const auto& f : r) {
    if (f.state != TrackingState::kTracking || f.new_origin) continue;
    int sum = 0;
    for (const char* d : {"orb", "gftt", "censure"})
      sum += f.useful_by_detector.count(d) ? f.useful_by_detector.at(d) : 0;
    EXPECT_EQ(sum, f.num_inliers) << "frame " << f.frame_index << ": the per-detector inliers add up to PnP's";
    orb += f.useful_by_detector.at("orb");
    lines += f.useful_by_detector.count("lsd") ? f.useful_by_detector.at("lsd") : 0;
  }
  std::map<std::string, double> mean;
  for (const auto& f : r) {
    for (const auto& [d, n] : f.useful_by_detector) mean[d] += static_cast<double>(n) / r.size();
  }
  for (const auto& [d, m] : mean) std::printf("%s: %.1f per frame\n", d.c_str(), m);
  EXPECT_GT(orb, 0);
  EXPECT_GT(lines, 0);
}

}  // namespace
}  // namespace mmvo
