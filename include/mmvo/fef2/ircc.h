// FEF² inter-class collaboration (IRCC, SPEC §5, thesis §4.4.2): point clusters around line
// baselines, cluster correspondence keyframe -> frame through the matches, and the verdict on
// each point match (Eq. 4.4).
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "mmvo/features/match_scorer.h"
#include "mmvo/features/types.h"
#include "mmvo/fef2/fef2_options.h"

namespace mmvo {

// A point feature of a frame: FrameFeatures::points[set].keypoints[index].
struct PointRef {
  int set = 0;
  int index = 0;
};

// One line cluster: a baseline and the point features inside its region.
struct LineCluster {
  int line_set = 0;               // FrameFeatures::lines index of the baseline
  int line_index = 0;             // keyline index of the baseline
  cv::Point2f start, end;         // baseline endpoints [px]
  float region_width_px = 0;      // cluster_width_factor x the segment's detected width [px]
  std::vector<PointRef> members;  // point features inside the region (the baseline not included)
  int NumMembers() const { return static_cast<int>(members.size()) + 1; }  // the baseline counts
};

// All clusters of one frame, with the reverse look-ups. A point may lie in several clusters (where
// lines meet, regions overlap): it is a member of each, as the thesis's regions are independent.
struct LineClusters {
  std::vector<LineCluster> clusters;
  std::vector<std::vector<std::vector<int>>> of_point;  // [set][keypoint] -> cluster ids (maybe empty)
  std::vector<std::vector<int>> of_line;                // [line set][keyline] -> cluster id or -1 (no baseline)
};

// The baselines of a frame: every segment of all line sets except the floor(drop_share x N)
// shortest (N = the frame's segments over all line sets; equal lengths ordered by set, index).
// Returned as (line set, keyline index), in set/index order.
std::vector<std::pair<int, int>> SelectBaselines(const FrameFeatures& features, double drop_share);

// Whether `p` lies in the cluster region of segment start–end: a rectangle centred on the segment,
// `region_width_px` wide and (length + region_width_px) long (half the width added beyond each
// end). The boundary belongs to the region. A zero-length segment gives a square.
bool InClusterRegion(const cv::Point2f& start, const cv::Point2f& end, float region_width_px, const cv::Point2f& p);

// Baselines and their members. Throws InvalidInput when a line set's widths_px does not have one
// width per keyline (the region cannot be built without it).
LineClusters BuildLineClusters(const FrameFeatures& features, const Fef2Options& options);

// For every source cluster, the target cluster it corresponds to, or -1: the target cluster T
// into which more than options.cluster_match_share of the source cluster's members are matched.
// A point member counts for T when one of its matches has its target point in T; the baseline
// counts for T when one of its line matches has T's baseline as target. Each member counts at
// most once per T. Ties between qualifying clusters go to the lower id.
std::vector<int> CorrespondClusters(const LineClusters& source, const LineClusters& target, const FrameMatches& matches,
                                    const Fef2Options& options);

// Eq. 4.4 as a verdict on one point match.
//   kAgree: the source point lies in a cluster with a correspondence and the target point lies in
//           the corresponding target cluster (for a point in several clusters, one such is enough);
//   kDisagree: the source point lies in at least one cluster with a correspondence and agrees with
//           none of them -> an outlier, dropped;
//   kNoVerdict: the source point lies in no cluster, or only in clusters without a correspondence.
//           The thesis leaves these open; they are not outliers and get outside_cluster_score.
enum class IrccVerdict { kAgree, kDisagree, kNoVerdict };

// Verdicts per point set, per match of FrameMatches::points.
std::vector<std::vector<IrccVerdict>> JudgeMatches(const LineClusters& source, const LineClusters& target,
                                                   const std::vector<int>& correspondence, const FrameMatches& matches);

// S_f,IRCC of a feature with IACC score `s_iacc` and the given verdict: +s_iacc, -s_iacc, or
// options.outside_cluster_score (0 by default; SPEC §5) for kNoVerdict.
double IrccScore(IrccVerdict verdict, double s_iacc, const Fef2Options& options);

}  // namespace mmvo
