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
const char* kStages[] = {"extraction", "matching", "scoring", "motion", "keyframe",
                         "map",        "ba",       "imu",     "pose",   "total"};
constexpr size_t kMeasuredColumns = 17;  // the columns after index,timestamp,state, before the stages
}  // namespace

ReplayOutputs::ReplayOutputs(const std::string& trajectory_path, const std::string& frames_path,
                             const std::string& header)
    : trajectory_(trajectory_path, header) {
  if (frames_path.empty()) return;
  frames_.emplace(frames_path, "per-frame report");
  std::string columns =
      "index,timestamp,state,origin,keyframe,is_keyframe,new_keyframe,new_origin,loss_event,features,matches,"
      "correspondences,inliers,inlier_rmse_px,lines,line_matches,map_matches,imu_prior,composition,feature_scale";
  for (const char* s : kStages) columns += std::string(",") + s + "_ms";
  frames_->WriteLine(columns);
}

void ReplayOutputs::Write(const FrameResult& r) {
  if (r.HasPose()) {
    trajectory_.Write(r.origin_id, {r.timestamp_s, r.T_origin_cam});
  } else {
    trajectory_.WriteComment(StrPrintf("lost %.6f", r.timestamp_s));
  }
  if (!frames_) return;
  // imu_prior: what the IMU gave this frame's motion prior (or predicted pose): none, the rotation
  // (translation from constant velocity) or the full motion.
  const char* imu = r.imu_prior ? (r.imu_full ? "full" : "rotation") : "none";
  std::string line =
      StrPrintf("%d,%.6f,%s,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%.3f,%d,%d,%d,%s,", r.frame_index, r.timestamp_s,
                ToString(r.state), r.origin_id, r.keyframe_index, r.is_keyframe ? 1 : 0, r.new_keyframe_index,
                r.new_origin ? 1 : 0, r.loss_event ? 1 : 0, r.num_features, r.num_matches, r.num_correspondences,
                r.num_inliers, r.inlier_rmse_px, r.num_lines, r.num_line_matches, r.num_map_matches, imu);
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
