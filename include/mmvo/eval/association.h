// One-to-one association of two timestamp lists (estimate ↔ ground truth, estimate ↔ frames), the
// rule of the TUM RGB-D benchmark's associate tool: among all pairs within the maximum difference,
// the pair with the smallest difference is taken first, and each stamp is used at most once.
#pragma once

#include <vector>

#include "mmvo/core/pose.h"

namespace mmvo {

struct StampMatch {
  int a = 0;            // index into the first list
  int b = 0;            // index into the second list
  double diff_s = 0.0;  // |a_stamp - b_stamp|
};

// Associates `a` with `b` (neither needs to be sorted); pairs with |a_i - b_j| <= max_diff_s are
// candidates. The result is sorted by index into `a`. Throws InvalidInput for max_diff_s < 0.
std::vector<StampMatch> AssociateStamps(const std::vector<double>& a, const std::vector<double>& b, double max_diff_s);

// The timestamps of a trajectory, in order.
std::vector<double> TrajectoryStamps(const Trajectory& trajectory);

// True for each stamp of `query` that has some stamp of `reference` within max_diff_s (not
// one-to-one: used to decide which frames of a sequence "have ground truth").
std::vector<bool> HasStampWithin(const std::vector<double>& query, const std::vector<double>& reference,
                                 double max_diff_s);

}  // namespace mmvo
