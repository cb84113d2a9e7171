#include "mmvo/eval/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/options.h"
#include "mmvo/eval/association.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

std::string StampSpan(const std::vector<double>& stamps) {
  if (stamps.empty()) return "no stamps";
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.3f .. %.3f s", *std::min_element(stamps.begin(), stamps.end()),
                *std::max_element(stamps.begin(), stamps.end()));
  return buf;
}

// One origin segment's associated poses, in estimate order.
struct SegmentData {
  Trajectory est, gt;
  std::vector<Vec3> est_pos, gt_pos;
};

}  // namespace

void EvalOptions::Visit(OptionVisitor& v) {
  v.Field("max_diff_s", &max_diff_s, "association window estimate/ground truth/frames [s]", Range::Positive());
  v.Field("rpe_delta", &rpe_delta, "RPE interval: <n>f frames or <x>s seconds");
  v.Field("rpe_convention", &rpe_convention, "RPE error convention", {"evo", "tum-script"});
  v.Field("alignment", &alignment, "ATE alignment (Umeyama, per origin)", {"se3", "sim3"});
  v.Field("gt_header_lines", &gt_header_lines, "lines skipped at the top of the ground truth", Range::AtLeast(0));
}

void EvalOptions::Validate() const {
  EvalOptions copy = *this;
  CheckRanges(VisitOf(&copy), "eval");
  try {
    ParseRpeDelta(rpe_delta);
  } catch (const InvalidInput& e) {
    throw ConfigError(std::string("eval: rpe_delta: ") + e.what());
  }
}

EvaluationResult EvaluateTrajectory(const Trajectory& ground_truth, const EstimateTrajectory& estimate,
                                    const EvalOptions& options, const std::vector<double>* frame_stamps_s) {
  options.Validate();
  const RpeDelta delta = ParseRpeDelta(options.rpe_delta);
  const RpeConvention convention = ParseRpeConvention(options.rpe_convention);
  const Alignment alignment = ParseAlignment(options.alignment);
  auto log = Logger("eval");

  EvaluationResult result;
  result.options = options;
  result.estimated_poses = static_cast<int>(estimate.poses.size());
  const std::vector<double> est_stamps = TrajectoryStamps(estimate.poses);
  const std::vector<double> gt_stamps = TrajectoryStamps(ground_truth);
  const std::vector<StampMatch> matches = AssociateStamps(est_stamps, gt_stamps, options.max_diff_s);
  if (matches.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%g s", options.max_diff_s);
    throw InvalidInput("no estimate pose has a ground-truth stamp within " + std::string(buf) + " (estimate " +
                       StampSpan(est_stamps) + ", ground truth " + StampSpan(gt_stamps) + ")");
  }
  std::vector<int> gt_of_est(estimate.poses.size(), -1);
  for (const StampMatch& m : matches) gt_of_est[m.a] = m.b;
  result.associated_poses = static_cast<int>(matches.size());
  if (result.associated_poses < result.estimated_poses) {
    log->info("{} of {} estimate poses have no ground truth within {} s",
              result.estimated_poses - result.associated_poses, result.estimated_poses, options.max_diff_s);
  }

  // Tolerance for Δ in seconds, from the whole associated estimate so all origins use the same.
  std::vector<double> associated_stamps;
  for (const StampMatch& m : matches) associated_stamps.push_back(est_stamps[m.a]);
  const double tolerance_s = HalfMedianInterval(associated_stamps);

  if (frame_stamps_s != nullptr) {
    result.completeness = ComputeCompleteness(*frame_stamps_s, gt_stamps, est_stamps, options.max_diff_s);
  }

  std::vector<double> ate_errors;
  for (const OriginSegment& segment : estimate.origins) {
    SegmentData data;
    for (int k = segment.begin; k < segment.end; ++k) {
      if (gt_of_est[k] < 0) continue;
      data.est.push_back(estimate.poses[k]);
      data.gt.push_back(ground_truth[gt_of_est[k]]);
      data.est_pos.push_back(estimate.poses[k].T_world_cam.translation());
      data.gt_pos.push_back(ground_truth[gt_of_est[k]].T_world_cam.translation());
    }
    OriginEvaluation origin;
    origin.origin_id = segment.origin_id;
    origin.poses = segment.size();
    origin.associated_poses = static_cast<int>(data.est.size());
    if (result.completeness) {
      int counted = 0;
      for (int k = segment.begin; k < segment.end; ++k) counted += result.completeness->pose_counted[k] ? 1 : 0;
      const int with_gt = result.completeness->frames_with_gt;
      origin.completeness_share = with_gt > 0 ? static_cast<double>(counted) / with_gt : 0.0;
    }
    const int origin_index = static_cast<int>(result.origins.size());
    if (!data.est.empty()) {
      const AteResult ate = ComputeAte(data.est_pos, data.gt_pos, alignment);
      origin.ate_m = ate.trans_m;
      origin.scale = ate.T_gt_est.scale;
      origin.scale_degenerate = ate.scale_degenerate;
      if (ate.scale_degenerate) {
        log->warn("origin {}: estimate positions coincide, Sim(3) scale undefined (left at 1)", origin.origin_id);
      }
      ate_errors.insert(ate_errors.end(), ate.errors_m.begin(), ate.errors_m.end());
      // RPE on the aligned estimate: the rigid part cancels in P_i^-1 P_j, a Sim(3) scale does not.
      Trajectory aligned = data.est;
      for (StampedPose& p : aligned) p.T_world_cam = ate.T_gt_est.Apply(p.T_world_cam);
      RpeResult rpe = ComputeRpe(aligned, data.gt, delta, convention, tolerance_s);
      origin.rpe_trans_m = rpe.trans_m;
      origin.rpe_pairs = static_cast<int>(rpe.pairs.size());
      const int offset = static_cast<int>(result.gt_positions.size());
      for (RpePair p : rpe.pairs) {
        p.i += offset;
        p.j += offset;
        result.rpe.pairs.push_back(p);
      }
      for (size_t k = 0; k < data.gt_pos.size(); ++k) {
        result.gt_positions.push_back(data.gt_pos[k]);
        result.aligned_est_positions.push_back(ate.aligned_est[k]);
        result.origin_index.push_back(origin_index);
      }
    }
    result.origins.push_back(origin);
  }
  result.ate_m = ComputeErrorStats(ate_errors);
  UpdateRpeStats(&result.rpe);
  if (result.rpe.pairs.empty()) {
    int longest = 0;
    for (const OriginEvaluation& o : result.origins) longest = std::max(longest, o.associated_poses);
    result.rpe_missing =
        "RPE delta " + delta.ToString() + " is longer than the trajectory: no pose pair fits in any origin (" +
        std::to_string(result.associated_poses) + " associated poses, " + StampSpan(associated_stamps) +
        ", longest origin " + std::to_string(longest) + " poses); a shorter --delta gives one";
    log->warn("{}", result.rpe_missing);
  }
  return result;
}

EvaluationResult EvaluateFiles(const EvalFiles& files, const EvalOptions& options) {
  options.Validate();
  TrajectoryReadOptions gt_options;
  gt_options.skip_header_lines = options.gt_header_lines;
  const Trajectory gt = ReadTumTrajectory(files.ground_truth, gt_options);
  if (gt.empty()) throw IoError(files.ground_truth, 0, "ground truth has no poses");
  const EstimateTrajectory est = ReadEstimateTrajectory(files.estimate);
  if (est.poses.empty()) throw IoError(files.estimate, 0, "estimate has no poses");
  std::vector<double> frames;
  if (!files.frames.empty()) frames = ReadFrameStamps(files.frames);
  try {
    return EvaluateTrajectory(gt, est, options, files.frames.empty() ? nullptr : &frames);
  } catch (const InvalidInput& e) {
    throw InvalidInput(files.estimate + " against " + files.ground_truth + ": " + e.what());
  }
}

}  // namespace mmvo
