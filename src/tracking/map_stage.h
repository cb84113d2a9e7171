// Internal: the tracker's local-map stage (tracker.map, SPEC §8) — the frame tracked against the
// landmarks of the keyframes around it after the frame -> keyframe estimate, and a new keyframe
// handed to the map (whose window bundle adjustment runs inline or on its own thread).
#pragma once

#include <spdlog/logger.h>

#include <vector>

#include "mmvo/core/jobs.h"
#include "mmvo/estimation/rotation_prior.h"
#include "mmvo/map/local_mapper.h"
#include "tracking/keyframe.h"
#include "tracking/keyframe_tracking.h"

namespace mmvo {

struct MapTrackInput {
  const FrameFeatures* features = nullptr;
  const std::vector<std::vector<Vec3>>* points_cam = nullptr;  // the frame's depth back-projection
  const KeyframeEstimate* estimate = nullptr;                  // the frame -> keyframe estimate (covariance, lines)
  Isometry3 T_origin_cam = Isometry3::Identity();              // ... as the frame's pose
  int keyframe_index = -1;                                     // the keyframe it was tracked against
  Isometry3 T_origin_kf = Isometry3::Identity();               // that keyframe's pose now
  RotationPrior rotation_prior;                                // the IMU's prior on R_cam_origin (or none)
  int frame_index = -1;                                        // for the log
  const RunJobs* run_jobs = nullptr;                           // for the projection search (null: serial)
};

struct MapTrackResult {
  bool refined = false;                            // the map refinement gave the pose
  Isometry3 T_origin_cam = Isometry3::Identity();  // refined, else the input pose
  int num_in_view = 0;                             // landmarks predicted visible
  std::vector<LandmarkMatch> inliers;              // landmark inliers of the refined pose
  double ms = 0.0;
};

MapTrackResult TrackAgainstMap(LocalMapper* mapper, const MapTrackInput& input, spdlog::logger* log);

struct MapInsertion {
  double insert_ms = 0.0;    // association, creation, fusion, culling (and map reuse's search)
  double ba_ms = 0.0;        // an inline bundle adjustment (0 in the background)
  int anchor_keyframe = -1;  // map reuse: the older keyframe brought back with it, -1: none
};

// `previous_id`: the keyframe before it (-1 for an origin's first) and `gyro` the IMU's rotation
// from it (a prior on R_previous_kf, or none), for the bundle adjustment's rotation term; `anchor`:
// an older keyframe map reuse verified against it (map_reuse.h), inserted after it.
MapInsertion AddKeyframeToMap(LocalMapper* mapper, const KeyframeCandidate& c, int previous_id,
                              const RotationPrior& gyro, int frame_index, spdlog::logger* log,
                              const AnchorKeyframe* anchor = nullptr);

}  // namespace mmvo
