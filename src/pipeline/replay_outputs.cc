#include "pipeline/replay_outputs.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "mmvo/core/error.h"
#include "mmvo/core/text_output.h"

namespace mmvo {

namespace {
// "map": tracking against the local map and keyframe insertion; "ba": bundle adjustment run inline;
// "pose": the time to the frame's pose (total less the keyframe insertion and inline BA after it).
const char* kStages[] = {"extraction", "matching", "scoring", "motion", "keyframe", "map",
                         "ba",         "imu",      "reloc",   "pose",   "total"};
constexpr size_t kMeasuredColumns = 19;  // the columns after index,timestamp,state, before the stages
}  // namespace

ReplayOutputs::ReplayOutputs(const std::string& trajectory_path, const std::string& frames_path,
                             const std::string& links_path, const std::string& header)
    : trajectory_(trajectory_path, header) {
  if (!links_path.empty()) {
    links_.emplace(links_path, "origin links");
    links_->WriteLine("# origin links (" + header + ")");
    links_->WriteLine(
        "# T_A_B maps origin B's coordinates into origin A's; covariance of xi = (rho [m], phi [rad]) with the true "
        "T_A_B = T_A_B * exp(xi), upper triangle row by row (21 values)");
    links_->WriteLine("# timestamp from_origin(B) to_origin(A) tx ty tz qx qy qz qw cov...");
  }
  if (frames_path.empty()) return;
  frames_.emplace(frames_path, "per-frame report");
  std::string columns =
      "index,timestamp,state,origin,keyframe,is_keyframe,new_keyframe,new_origin,loss_event,reloc,reloc_candidates,"
      "features,matches,"
      "correspondences,inliers,inlier_rmse_px,lines,line_matches,map_matches,imu_prior,composition,feature_scale";
  for (const char* s : kStages) columns += std::string(",") + s + "_ms";
  frames_->WriteLine(columns);
}

void ReplayOutputs::Write(const FrameResult& r) {
  if (links_ && r.link) {
    const OriginLink& l = *r.link;
    const Quat q(l.T_to_from.rotation());
    const Vec3 t = l.T_to_from.translation();
    std::string line = StrPrintf("%.6f %d %d %.7f %.7f %.7f %.7f %.7f %.7f %.7f", l.timestamp_s, l.from_origin,
                                 l.to_origin, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) line += StrPrintf(" %.6g", l.covariance(i, j));
    }
    links_->WriteLine(line);
  }
  if (r.HasPose()) {
    trajectory_.Write(r.origin_id, {r.timestamp_s, r.T_origin_cam});
  } else {
    trajectory_.WriteComment(StrPrintf("lost %.6f", r.timestamp_s));
  }
  if (!frames_) return;
  // imu_prior: what the IMU gave this frame's motion prior (or predicted pose): none, the rotation
  // (translation from constant velocity) or the full motion.
  const char* imu = r.imu_prior ? (r.imu_full ? "full" : "rotation") : "none";
  // reloc: whether the frame was relocalised against the keyframe database (tracker.reloc).
  const char* reloc = !r.reloc_attempted ? "none" : (r.relocalised ? "succeeded" : "failed");
  std::string line = StrPrintf("%d,%.6f,%s,%d,%d,%d,%d,%d,%d,%s,%d,%d,%d,%d,%d,%.3f,%d,%d,%d,%s,", r.frame_index,
                               r.timestamp_s, ToString(r.state), r.origin_id, r.keyframe_index, r.is_keyframe ? 1 : 0,
                               r.new_keyframe_index, r.new_origin ? 1 : 0, r.loss_event ? 1 : 0, reloc,
                               r.reloc_candidates, r.num_features, r.num_matches, r.num_correspondences, r.num_inliers,
                               r.inlier_rmse_px, r.num_lines, r.num_line_matches, r.num_map_matches, imu);
  // composition: the detectors that ran, '+'-separated (the time budget's choice, budget.h).
  for (size_t i = 0; i < r.stages_run.size(); ++i) line += (i ? "+" : "") + r.stages_run[i];
  line += StrPrintf(",%.3f", r.feature_scale);
  for (const char* s : kStages) {
    const auto it = r.stage_ms.find(s);
    line += StrPrintf(",%.3f", it == r.stage_ms.end() ? 0.0 : it->second);
  }
  frames_->WriteLine(line);
}

void ReplayOutputs::NoteCorrupt(int index, double timestamp_s, const std::string& error) {
  trajectory_.WriteComment("corrupt frame " + std::to_string(index) + ": " + error);
  WriteUntrackedLine(index, timestamp_s, "corrupt");
}

void ReplayOutputs::NoteDropped(int index, double timestamp_s) { WriteUntrackedLine(index, timestamp_s, "dropped"); }

void ReplayOutputs::WriteUntrackedLine(int index, double timestamp_s, const char* state) {
  if (!frames_) return;
  // Empty, not zero: nothing was measured on this frame, and averages over a column skip it.
  frames_->WriteLine(StrPrintf("%d,%.6f,%s", index, timestamp_s, state) +
                     std::string(kMeasuredColumns + sizeof(kStages) / sizeof(kStages[0]), ','));
}

}  // namespace mmvo
