#include "tracking/budget_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void BudgetOptions::Visit(OptionVisitor& v) {
  v.Field("clock", &clock, "stage costs: measured, nominal (deterministic), auto (measured in realtime/live)",
          {"auto", "measured", "nominal"});
  v.Field("period_fraction", &period_fraction, "budget_ms -1: this fraction of the frame period",
          Range::Closed(0.05, 4.0));
  v.Field("enough_inliers", &enough_inliers, "drop extra detectors while the rest give this many inliers (0: off)",
          Range::NonNegative());
  v.Field("min_inliers", &min_inliers, "fewer inliers on the last frame: every stage runs", Range::NonNegative());
  v.Field("line_weight", &line_weight, "point inliers one line correspondence counts for", Range::NonNegative());
  v.Field("min_feature_scale", &min_feature_scale, "lowest fraction of each detector's max_features",
          Range::Closed(0.05, 1.0));
  v.Field("probe_period_frames", &probe_period_frames, "a dropped stage runs again this often [frames]",
          Range::AtLeast(1));
  v.Field("probe_frames", &probe_frames, "frames a probe lasts", Range::NonNegative());
  v.Field("smoothing", &smoothing, "weight of the newest frame in the running means", Range::Closed(0.01, 1.0));
  v.Field("headroom", &headroom, "fraction of the budget planned for", Range::Closed(0.1, 1.0));
}

void BudgetOptions::Validate() const {
  BudgetOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.budget");
  if (probe_frames >= probe_period_frames) {
    throw ConfigError("tracker.budget.probe_frames (" + std::to_string(probe_frames) +
                      ") must be below tracker.budget.probe_period_frames (" + std::to_string(probe_period_frames) +
                      ")");
  }
}

namespace {

// Nominal cost of a stage at 640 x 480, full feature count, detection plus description [ms]: the
// per-stage means of the default configuration on the TUM clips on the 2-core reference machine
// (docs/BENCHMARKS.md). A detector not in the table counts as kUnknownMs.
constexpr double kUnknownMs = 3.0;
double NominalMs(const std::string& name) {
  if (name == "orb") return 5.0;
  if (name == "gftt") return 3.5;
  if (name == "censure") return 5.0;
  if (name == "lsd") return 4.0;
  return kUnknownMs;
}
constexpr double kNominalParallel = 0.65;  // extraction wall time / summed stage times, 2 cores, parallel on
constexpr int kWarmupPlans = 3;            // plans before the controller drops anything

}  // namespace

BudgetController::BudgetController(const BudgetOptions& options, double budget_ms, const FeatureOptions& features,
                                   const std::vector<std::string>& protected_detectors, int image_pixels)
    : options_(options), budget_ms_(budget_ms) {
  options_.Validate();
  if (!(budget_ms > 0.0 || budget_ms == -1.0)) {
    throw ConfigError("tracker.budget_ms: the controller needs a budget > 0 [ms] or -1 (the frame period)");
  }
  const double area = static_cast<double>(image_pixels) / (640.0 * 480.0);
  for (size_t i = 0; i < features.detectors.size(); ++i) {
    Stage s;
    s.name = features.detectors[i];
    s.always = i == 0 ||
               std::find(protected_detectors.begin(), protected_detectors.end(), s.name) != protected_detectors.end();
    s.nominal_ms = NominalMs(s.name) * area;
    stages_.push_back(s);
  }
  num_points_ = stages_.size();
  for (const std::string& name : features.line_detectors) {
    Stage s;
    s.name = name;
    s.line = true;
    s.nominal_ms = NominalMs(name) * area;
    stages_.push_back(s);
  }
  for (const Stage& s : stages_) names_.push_back(s.name);
  // Sequential detectors: the wall time is the sum of the stage times.
  nominal_parallel_ = features.parallel ? kNominalParallel : 1.0;
  parallel_factor_ = nominal_parallel_;
  SetMeasuredClock(options_.clock == "measured");
}

void BudgetController::SetMeasuredClock(bool measured) {
  std::lock_guard<std::mutex> lock(mu_);
  if (options_.clock == "auto")
    measured_ = measured;
  else
    measured_ = options_.clock == "measured";
}

// Detection costs the same at any feature count; description and selection scale with it.
double BudgetController::StageCost(const Stage& s, double scale) const {
  const double full = measured_ && s.has_cost ? s.cost_ms : s.nominal_ms;
  return s.line ? full : full * (0.5 + 0.5 * scale);
}

double BudgetController::Predict(const std::vector<bool>& run, double scale) const {
  double sum = 0.0;
  for (size_t i = 0; i < stages_.size(); ++i) {
    if (run[i]) sum += StageCost(stages_[i], scale);
  }
  const double tracking = measured_ && has_tracking_ ? tracking_ms_ : 8.0;
  return tracking + (measured_ ? parallel_factor_ : nominal_parallel_) * sum;
}

BudgetPlan BudgetController::Plan(double timestamp_s) {
  std::lock_guard<std::mutex> lock(mu_);
  ++plans_;
  if (has_t_ && timestamp_s > last_t_) {
    const double dt_ms = 1000.0 * (timestamp_s - last_t_);
    // A gap (dropped or missing frames) longer than 3 periods says nothing about the rate.
    if (period_ms_ == 0.0)
      period_ms_ = dt_ms;
    else if (dt_ms < 3.0 * period_ms_)
      period_ms_ += options_.smoothing * (dt_ms - period_ms_);
  }
  last_t_ = timestamp_s;
  has_t_ = true;

  const double budget = budget_ms_ > 0.0 ? budget_ms_ : options_.period_fraction * period_ms_;
  BudgetPlan plan;
  plan.budget_ms = budget;
  std::vector<bool> run(stages_.size(), true);
  double scale = 1.0;
  if (!recover_ && plans_ > kWarmupPlans && budget > 0.0) {
    // Usefulness per ms: what a stage gives for its cost (unknown usefulness counts as high).
    const auto value = [&](size_t i) {
      const Stage& s = stages_[i];
      const double useful = s.has_useful ? s.share : 1e9;
      return useful / std::max(0.1, StageCost(s, 1.0));
    };
    const auto cheapest_to_lose = [&](bool points_only, bool need_useful) {
      size_t best = stages_.size();
      for (size_t i = 0; i < stages_.size(); ++i) {
        const Stage& s = stages_[i];
        if (!run[i] || s.always || (points_only && s.line) || (need_useful && !s.has_useful)) continue;
        if (best == stages_.size() || value(i) < value(best)) best = i;
      }
      return best;
    };
    // Enough without it: the other point stages' expected inliers reach enough_inliers.
    while (options_.enough_inliers > 0 && has_all_) {
      const size_t c = cheapest_to_lose(true, true);
      if (c == stages_.size()) break;
      double rest = 0.0;
      bool known = true;
      for (size_t i = 0; i < num_points_; ++i) {
        if (!run[i] || i == c) continue;
        if (!stages_[i].has_useful) known = false;
        rest += stages_[i].share;
      }
      if (!known || rest * all_inliers_ < options_.enough_inliers) break;
      run[c] = false;
    }
    // Time: the contention the latency shows beyond the frame's own cost counts as load.
    double load = 1.0;
    if (measured_ && has_latency_ && has_tracking_) {
      load = std::max(1.0, latency_ms_ / std::max(1.0, Predict(run, scale_)));
    }
    const double target = options_.headroom * budget / load;
    while (Predict(run, 1.0) > target) {
      const size_t c = cheapest_to_lose(false, false);
      if (c == stages_.size()) break;
      run[c] = false;
    }
    // Then fewer features everywhere: Predict is linear in the scale.
    const double at_one = Predict(run, 1.0), at_zero = Predict(run, 0.0);
    if (at_one > target && at_one > at_zero) {
      scale = std::clamp((target - at_zero) / (at_one - at_zero), options_.min_feature_scale, 1.0);
    }
    // Probes: a stage dropped for long runs again for a while, so that its usefulness stays known
    // (and a keyframe with its features exists when it is worth taking back).
    for (size_t i = 0; i < stages_.size(); ++i) {
      Stage& s = stages_[i];
      if (run[i]) {
        s.dropped_at = -1;
        continue;
      }
      if (s.dropped_at < 0) s.dropped_at = plans_;
      const int since = plans_ - s.dropped_at;
      if (options_.probe_frames > 0 && since >= options_.probe_period_frames &&
          since % options_.probe_period_frames < options_.probe_frames) {
        run[i] = true;
      }
    }
  } else {
    for (Stage& s : stages_) s.dropped_at = -1;
  }
  scale_ = scale;
  plan.extraction.run_points.assign(run.begin(), run.begin() + static_cast<long>(num_points_));
  plan.extraction.run_lines.assign(run.begin() + static_cast<long>(num_points_), run.end());
  plan.extraction.feature_scale = scale;
  for (size_t i = 0; i < stages_.size(); ++i) {
    if (run[i]) plan.stages_run.push_back(stages_[i].name);
  }
  return plan;
}

void BudgetController::Observe(const BudgetFeedback& f) {
  std::lock_guard<std::mutex> lock(mu_);
  const double a = options_.smoothing;
  const auto mean = [a](double* m, bool* has, double x) {
    *m = *has ? *m + a * (x - *m) : x;
    *has = true;
  };
  // The inliers the frame would have had with every point stage: its inliers over the shares of
  // the stages that ran (all of them, or shares not known yet: its inliers). Shares are then
  // measured against that, so that those of running and of dropped stages stay comparable.
  double cost_sum = 0.0, point_useful = 0.0, ran_share = 0.0;
  bool shares_known = true;
  for (size_t i = 0; i < num_points_ && i < f.stages.size(); ++i) {
    if (!f.stages[i].ran) continue;
    if (f.stages[i].keyframe_had) point_useful += f.stages[i].useful;
    ran_share += stages_[i].share;
    shares_known = shares_known && stages_[i].has_useful;
  }
  const double all_inliers = shares_known && ran_share > 0.0 ? point_useful / std::min(1.0, ran_share) : point_useful;
  for (size_t i = 0; i < stages_.size() && i < f.stages.size(); ++i) {
    Stage& s = stages_[i];
    const BudgetStageFeedback& b = f.stages[i];
    if (!b.ran) continue;
    cost_sum += b.cost_ms;
    const double full = s.line ? b.cost_ms : b.cost_ms / (0.5 + 0.5 * f.feature_scale);
    mean(&s.cost_ms, &s.has_cost, full);
    if (b.keyframe_had && f.tracked && all_inliers > 0.0) {
      const double useful = s.line ? options_.line_weight * b.useful : b.useful;
      mean(&s.share, &s.has_useful, useful / all_inliers);
    }
  }
  if (f.tracked && all_inliers > 0.0) mean(&all_inliers_, &has_all_, all_inliers);
  if (cost_sum > 0.0 && f.extraction_ms > 0.0) {
    parallel_factor_ += a * (std::clamp(f.extraction_ms / cost_sum, 0.3, 1.5) - parallel_factor_);
  }
  mean(&tracking_ms_, &has_tracking_, f.tracking_ms);
  recover_ = !f.tracked || f.inliers < options_.min_inliers;
}

void BudgetController::ObserveLatency(double latency_ms) {
  std::lock_guard<std::mutex> lock(mu_);
  latency_ms_ = has_latency_ ? latency_ms_ + options_.smoothing * (latency_ms - latency_ms_) : latency_ms;
  has_latency_ = true;
}

}  // namespace mmvo
