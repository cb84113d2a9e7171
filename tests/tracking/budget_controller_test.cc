// The time budget's controller on made-up feedback: what it drops first, what it keeps, when it
// scales feature counts, recovery, probes, the frame-period budget, latency as load, validation.
#include "tracking/budget_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

FeatureOptions FourStages() {
  FeatureOptions f;
  f.detectors = {"orb", "gftt", "censure"};
  f.line_detectors = {"lsd"};
  return f;
}

bool Runs(const BudgetPlan& p, const std::string& name) {
  return std::find(p.stages_run.begin(), p.stages_run.end(), name) != p.stages_run.end();
}

// Feedback for a frame that ran `plan`: each stage that ran gives `useful[i]` and costs `cost_ms[i]`.
BudgetFeedback Feedback(const BudgetController& c, const BudgetPlan& plan, const std::vector<double>& useful,
                        const std::vector<double>& cost_ms, double tracking_ms = 8.0) {
  BudgetFeedback f;
  f.tracked = true;
  f.feature_scale = plan.extraction.feature_scale;
  double sum = 0.0;
  int inliers = 0;
  for (size_t i = 0; i < c.StageNames().size(); ++i) {
    BudgetStageFeedback s;
    s.ran = Runs(plan, c.StageNames()[i]);
    s.keyframe_had = true;
    s.useful = s.ran ? useful[i] : 0.0;
    s.cost_ms = s.ran ? cost_ms[i] : 0.0;
    sum += s.cost_ms;
    if (s.ran && i < c.NumPointStages()) inliers += static_cast<int>(useful[i]);
    f.stages.push_back(s);
  }
  f.inliers = inliers;
  f.extraction_ms = 0.65 * sum;
  f.tracking_ms = tracking_ms;
  return f;
}

// Runs `frames` frames at 30 Hz with fixed per-stage usefulness and cost; returns the last plan.
BudgetPlan RunFrames(BudgetController* c, int frames, const std::vector<double>& useful,
                     const std::vector<double>& cost_ms, double tracking_ms = 8.0, double* t = nullptr) {
  double local_t = 0.0;
  double& time = t ? *t : local_t;
  BudgetPlan plan;
  for (int k = 0; k < frames; ++k) {
    plan = c->Plan(time);
    c->Observe(Feedback(*c, plan, useful, cost_ms, tracking_ms));
    time += 1.0 / 30.0;
  }
  return plan;
}

TEST(BudgetController, AmpleBudgetRunsEverythingAtFullScale) {
  BudgetController c(BudgetOptions{}, 100.0, FourStages(), {}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 20, {200, 150, 50, 30}, {5, 3.5, 5, 4});
  EXPECT_EQ(p.stages_run, (std::vector<std::string>{"orb", "gftt", "censure", "lsd"}));
  EXPECT_DOUBLE_EQ(p.extraction.feature_scale, 1.0);
  EXPECT_DOUBLE_EQ(p.budget_ms, 100.0);
}

TEST(BudgetController, TightBudgetDropsTheLeastUsefulPerMsAndKeepsTheFirstDetector) {
  // Nominal clock: orb 5 + gftt 3.5 + censure 5 + lsd 4 ms, x0.65 in parallel, + 8 ms tracking = 19.4 ms.
  BudgetController c(BudgetOptions{}, 17.0, FourStages(), {}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 20, {200, 150, 10, 30}, {5, 3.5, 5, 4});
  EXPECT_TRUE(Runs(p, "orb"));
  EXPECT_FALSE(Runs(p, "censure")) << "censure gives 10 inliers for 5 ms: the first to go";
  EXPECT_TRUE(Runs(p, "gftt"));
  // A budget below what orb alone needs: everything else goes and the feature counts shrink.
  BudgetController tiny(BudgetOptions{}, 9.0, FourStages(), {}, 640 * 480);
  const BudgetPlan q = RunFrames(&tiny, 20, {200, 150, 10, 30}, {5, 3.5, 5, 4});
  EXPECT_EQ(q.stages_run, std::vector<std::string>{"orb"});
  EXPECT_LT(q.extraction.feature_scale, 1.0);
  EXPECT_GE(q.extraction.feature_scale, BudgetOptions{}.min_feature_scale);
}

TEST(BudgetController, LowTextureKeepsLinesAndGftt) {
  // Few corners: oFAST gives little, GFTT and the lines carry the estimate; room for one extra stage
  // beyond two.
  BudgetController c(BudgetOptions{}, 18.0, FourStages(), {}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 20, {70, 60, 5, 40}, {5, 3.5, 5, 4});
  EXPECT_TRUE(Runs(p, "gftt"));
  EXPECT_TRUE(Runs(p, "lsd"));
  EXPECT_FALSE(Runs(p, "censure"));
}

TEST(BudgetController, EnoughInliersDropsExtrasWithoutTimePressure) {
  BudgetOptions o;
  o.enough_inliers = 250;
  BudgetController c(o, 100.0, FourStages(), {}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 20, {300, 150, 60, 30}, {5, 3.5, 5, 4});
  EXPECT_TRUE(Runs(p, "orb"));
  EXPECT_FALSE(Runs(p, "censure"));
  EXPECT_FALSE(Runs(p, "gftt")) << "orb's 300 inliers are enough";
  EXPECT_TRUE(Runs(p, "lsd")) << "line stages are not dropped for enough point inliers";
}

TEST(BudgetController, WeakFrameBringsEverythingBack) {
  BudgetController c(BudgetOptions{}, 9.0, FourStages(), {}, 640 * 480);
  BudgetPlan p = RunFrames(&c, 20, {200, 150, 10, 30}, {5, 3.5, 5, 4});
  ASSERT_EQ(p.stages_run.size(), 1u);
  BudgetFeedback weak = Feedback(c, p, {20, 0, 0, 0}, {5, 0, 0, 0});  // 20 inliers < min_inliers
  c.Observe(weak);
  p = c.Plan(1.0);
  EXPECT_EQ(p.stages_run.size(), 4u);
  EXPECT_DOUBLE_EQ(p.extraction.feature_scale, 1.0);
}

TEST(BudgetController, DroppedStageIsProbedAgain) {
  BudgetOptions o;
  o.probe_period_frames = 30;
  o.probe_frames = 5;
  BudgetController c(o, 17.0, FourStages(), {}, 640 * 480);
  double t = 0.0;
  int censure_runs = 0;
  for (int k = 0; k < 120; ++k) {
    const BudgetPlan p = c.Plan(t);
    if (k >= 10 && Runs(p, "censure")) ++censure_runs;
    c.Observe(Feedback(c, p, {200, 150, 10, 30}, {5, 3.5, 5, 4}));
    t += 1.0 / 30.0;
  }
  // Dropped from the 4th plan on; probed for 5 frames every 30: 3 probes in 120 frames.
  EXPECT_EQ(censure_runs, 15);
}

TEST(BudgetController, FramePeriodBudget) {
  BudgetOptions o;
  o.period_fraction = 0.5;
  BudgetController c(o, -1.0, FourStages(), {}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 30, {200, 150, 50, 30}, {5, 3.5, 5, 4});
  EXPECT_NEAR(p.budget_ms, 0.5 * 1000.0 / 30.0, 1e-6);
}

TEST(BudgetController, MeasuredCostsAndLatencyLowerTheCost) {
  BudgetOptions o;
  o.clock = "auto";
  BudgetController c(o, 30.0, FourStages(), {}, 640 * 480);
  c.SetMeasuredClock(true);
  // Measured: 5 + 3.5 + 5 + 4 ms x 0.65 + 8 ms = 19.4 ms fits 0.9 x 30 ms.
  double t = 0.0;
  BudgetPlan p = RunFrames(&c, 20, {200, 150, 50, 30}, {5, 3.5, 5, 4}, 8.0, &t);
  EXPECT_EQ(p.stages_run.size(), 4u);
  // The frames now wait: latency 60 ms, three times their own cost (another process on the cores).
  for (int k = 0; k < 20; ++k) {
    p = c.Plan(t);
    c.Observe(Feedback(c, p, {200, 150, 50, 30}, {5, 3.5, 5, 4}));
    c.ObserveLatency(60.0);
    t += 1.0 / 30.0;
  }
  EXPECT_LT(p.stages_run.size(), 4u);
  EXPECT_TRUE(Runs(p, "orb"));
}

TEST(BudgetController, LocalMapDetectorsAlwaysRun) {
  BudgetController c(BudgetOptions{}, 9.0, FourStages(), {"gftt"}, 640 * 480);
  const BudgetPlan p = RunFrames(&c, 20, {200, 5, 10, 30}, {5, 3.5, 5, 4});
  EXPECT_TRUE(Runs(p, "orb"));
  EXPECT_TRUE(Runs(p, "gftt"));
}

TEST(BudgetOptions, ImpossibleValuesNameTheirKey) {
  TrackerOptions t;
  t.budget_ms = -2.0;
  try {
    t.Validate();
    FAIL() << "budget_ms -2 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.budget_ms"), std::string::npos) << e.what();
  }
  BudgetOptions o;
  o.probe_frames = o.probe_period_frames;
  try {
    o.Validate();
    FAIL() << "probe_frames >= probe_period_frames accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.budget.probe_frames"), std::string::npos) << e.what();
  }
  o = BudgetOptions{};
  o.clock = "sundial";
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace mmvo
