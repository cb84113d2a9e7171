// Internal: the time budget's controller (mmvo/tracking/budget.h). Plan() runs where extraction
// runs (Tracker::Prepare, possibly another thread), Observe() and ObserveLatency() where tracking
// runs; a mutex keeps them apart.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "mmvo/features/extractor.h"
#include "mmvo/tracking/budget.h"

namespace mmvo {

// What one frame's extraction runs.
struct BudgetPlan {
  ExtractionPlan extraction;
  std::vector<std::string> stages_run;  // point then line detectors that run, configuration order
  double budget_ms = 0.0;               // the budget this frame was planned for (0: none known yet)
};

// What tracking learned from one frame, per stage (point detectors, then line detectors).
struct BudgetStageFeedback {
  bool ran = false;
  bool keyframe_had = false;  // the keyframe it was matched against had features of this stage
  double useful = 0.0;        // PnP inliers (points) or line correspondences (lines)
  double cost_ms = 0.0;       // its detection plus its share of description
};

struct BudgetFeedback {
  std::vector<BudgetStageFeedback> stages;
  double extraction_ms = 0.0;  // wall time of the extraction
  double tracking_ms = 0.0;    // the rest of the frame
  double feature_scale = 1.0;  // the scale the frame ran at
  bool tracked = false;
  int inliers = 0;
};

class BudgetController {
 public:
  // `budget_ms` > 0: fixed; -1: options.period_fraction x the frame period. `protected_detectors`
  // always run (with the first point detector).
  BudgetController(const BudgetOptions& options, double budget_ms, const FeatureOptions& features,
                   const std::vector<std::string>& protected_detectors, int image_pixels);

  // Measured stage costs instead of the nominal table (clock: auto in realtime / live input).
  void SetMeasuredClock(bool measured);
  BudgetPlan Plan(double timestamp_s);
  void Observe(const BudgetFeedback& feedback);
  void ObserveLatency(double latency_ms);

  // Names of the stages, point detectors then line detectors (BudgetFeedback::stages order).
  const std::vector<std::string>& StageNames() const { return names_; }
  size_t NumPointStages() const { return num_points_; }

 private:
  struct Stage {
    std::string name;
    bool line = false;
    bool always = false;      // first point detector or a local-map detector
    double nominal_ms = 3.0;  // at full scale, this image size
    double cost_ms = 0.0;     // running mean at full scale (measured clock)
    bool has_cost = false;
    // Running mean of its share of the frame's inliers (lines: weighted line correspondences over
    // the frame's point inliers). A share, not a count: inliers fall as a keyframe ages, and the
    // share of a stage that stopped running stays comparable with the shares of those still running.
    double share = 0.0;
    bool has_useful = false;
    int dropped_at = -1;  // plan number it was dropped at (-1: running)
  };
  double StageCost(const Stage& s, double scale) const;
  double Predict(const std::vector<bool>& run, double scale) const;

  BudgetOptions options_;
  double budget_ms_;
  std::vector<Stage> stages_;
  std::vector<std::string> names_;
  size_t num_points_ = 0;

  mutable std::mutex mu_;
  bool measured_ = false;
  int plans_ = 0;
  double last_t_ = 0.0;
  bool has_t_ = false;
  double period_ms_ = 0.0;    // running mean of the frame period
  double tracking_ms_ = 8.0;  // running mean of the tracking part (nominal until measured)
  bool has_tracking_ = false;
  double parallel_factor_ = 1.0;   // extraction wall time / sum of stage costs
  double nominal_parallel_ = 1.0;  // its nominal value (1 with features.parallel off)
  double latency_ms_ = 0.0;
  bool has_latency_ = false;
  double scale_ = 1.0;
  double all_inliers_ = 0.0;  // running estimate of a frame's inliers had every point stage run
  bool has_all_ = false;
  bool recover_ = true;  // the last frame was weak (or none yet): run everything
};

}  // namespace mmvo
