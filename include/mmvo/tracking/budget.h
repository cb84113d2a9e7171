// The time budget and dynamic feature composition (the thesis's outlook; SPEC "beyond").
//
//   tracker:
//     budget_ms: 0          # time per frame [ms]: 0 = off (the fixed composition of `features:`),
//                           # -1 = the frame period measured from the timestamps (x period_fraction)
//     budget:
//       clock: auto         # where stage costs come from: measured (this machine, now), nominal
//                           # (a fixed table: deterministic), auto = measured in --realtime and
//                           # live input, nominal in offline replay
//       enough_inliers: 0   # drop an extra detector while the others are expected to give this
//                           # many PnP inliers (0: drop only for time)
//       ...                 # see BudgetOptions
//
// Per frame the controller chooses which point and line detectors run and how many features each
// extracts. Each stage has a cost (ms per frame, its detection and its share of description) and a
// usefulness (PnP inliers per frame from its features; line stages: line correspondences, weighted
// by line_weight), both smoothed over the frames where the stage ran and the keyframe had its
// features. The first point detector and the local map's detectors always run. A detector is dropped
// (lowest usefulness per ms first) when the predicted frame time exceeds the budget, or — with
// enough_inliers — when the others suffice; then every feature count is scaled down (to
// min_feature_scale) until the frame fits. A dropped detector runs again for probe_frames every
// probe_period_frames, and everything runs again when the last frame had fewer than min_inliers
// (low texture, recovery). In --realtime and live input the measured arrival-to-pose latency also
// counts as pressure: the tracker lowers its cost before frames queue up and drop.
//
// With budget_ms = 0 the tracker runs exactly as without this section. With a measured clock the
// choices depend on the machine's speed and load, so runs are not bit-reproducible; the nominal
// clock (the default offline) keeps them deterministic.
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

struct BudgetOptions {
  std::string clock = "auto";      // auto | measured | nominal
  double period_fraction = 1.0;    // budget_ms = -1: this fraction of the frame period
  int enough_inliers = 0;          // >0: drop extras while the rest give this many inliers
  int min_inliers = 60;            // the last frame had fewer: every stage runs (full scale)
  double line_weight = 2.0;        // point inliers one line correspondence counts for
  double min_feature_scale = 0.4;  // lowest fraction of a detector's max_features
  int probe_period_frames = 150;   // a dropped stage runs again this often ...
  int probe_frames = 20;           // ... for this many frames
  double smoothing = 0.2;          // weight of the newest frame in the running means
  double headroom = 0.9;           // plan for this fraction of the budget

  void Visit(OptionVisitor& v);
  void Validate() const;
};

}  // namespace mmvo
