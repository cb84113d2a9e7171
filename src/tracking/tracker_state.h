// Internal: the tracking half's state — the current origin with its keyframes, motion model, local
// map and IMU estimator — and the few operations that keep it consistent: one reset of an origin,
// the start of one, a keyframe change with its map insertion, a bundle adjustment's corrections.
// The stages themselves (keyframe_tracking.h, imu_prior.h, map_stage.h, ...) are functions of
// their inputs; Tracker::Track composes them over this state.
#pragma once

#include <spdlog/logger.h>

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "core/job_pool.h"
#include "mmvo/core/camera.h"
#include "mmvo/core/jobs.h"
#include "mmvo/features/match_scorer.h"
#include "mmvo/imu/inertial_estimator.h"
#include "mmvo/map/local_mapper.h"
#include "mmvo/reloc/keyframe_database.h"
#include "mmvo/reloc/place_descriptor.h"
#include "mmvo/tracking/frame_processor.h"
#include "mmvo/tracking/motion_model.h"
#include "mmvo/tracking/tracker_options.h"
#include "tracking/imu_prior.h"
#include "tracking/keyframe_history.h"
#include "tracking/keyframe_tracking.h"
#include "tracking/map_stage.h"

namespace mmvo {

MapInsertion& operator+=(MapInsertion& a, const MapInsertion& b);

// Whether the configuration reuses older keyframes in its local map (tracker.map.reuse).
bool MapReuse(const TrackerOptions& o);

struct TrackerState {
  // `extracting`: the extraction half's count of frames being extracted (for the map's BA thread).
  TrackerState(const TrackerOptions& o, const PinholeCamera& c, const std::atomic<int>* extracting);

  // One frame -> keyframe attempt against the current keyframe, from its motion prior.
  struct Attempt {
    Isometry3 T_origin_kf = Isometry3::Identity();
    ImuFramePrior prior;
    KeyframeEstimate estimate;
  };
  Attempt TrackKeyframe(const RgbdFrame& frame, const FrameFeatures& features, bool imu_covered) const;
  // The keyframe's pose: the map's (refined by bundle adjustment) when there is one.
  Isometry3 CurrentKeyframePose() const;
  // Makes the candidate the keyframe and hands it to the map (-1: it anchors a new origin). With
  // `defer`, the map's insertion waits for InsertPending() (the frame's pose goes out first).
  // `frame`: the candidate's own frame when it is the current one (map reuse verifies against its
  // depth; tracker.map.reuse).
  MapInsertion SetKeyframe(const KeyframeCandidate& c, int correspondences_to_previous, int frame_index,
                           bool defer = false, const RgbdFrame* frame = nullptr);
  // The deferred insertion of the last SetKeyframe(defer), if one waits (else nothing, zero times).
  MapInsertion InsertPending();
  // A bundle adjustment result: the keyframe log takes the refined poses, and whatever was
  // tracked against the keyframe moves with it.
  void ApplyMapUpdate(const MapOptimisationUpdate& u);
  // A bundle adjustment finished since the last frame, taken in at the frame boundary (what it
  // did into `r`).
  void TakeMapUpdate(FrameResult* r);
  // The frame's keypoints and line endpoints moved to its timestamp (tracker.rolling_shutter, a
  // camera with a readout time, once the motion model has a velocity).
  void CompensateShutter(const RgbdFrame& frame, FrameFeatures* features) const;
  // The one reset of an origin (a loss, a new origin, Tracker::Reset): no keyframe, motion
  // history, map or IMU state of it remains; the origin counter keeps counting.
  void ResetOrigin();
  // Anchors a new origin at the candidate (its result's origin fields into `r`); the map's
  // insertion is deferred (InsertPending).
  void StartOrigin(const KeyframeCandidate& c, FrameResult* r);
  // A loss of tracking with relocalisation (tracker.reloc): the origin and its map stay, the
  // keyframe, motion history and IMU state go; frames are lost until Resume (or until
  // reloc.max_wait_s, then ResetOrigin).
  void LoseTracking(double timestamp_s);
  // Relocalising: an origin without a keyframe.
  bool Relocalising() const { return origin_id >= 0 && !keyframes.keyframe(); }
  // A relocalised frame (its candidate at the found pose) becomes the keyframe of the same origin
  // (which has none: RelocaliseFrame dropped it); the map's insertion is deferred (InsertPending).
  void Resume(const KeyframeCandidate& c, FrameResult* r);

  TrackerOptions options;
  PinholeCamera camera;
  std::unique_ptr<MatchScorer> scorer;
  KeyframeHistory keyframes;
  std::unique_ptr<LocalMapper> mapper;          // null without tracker.map.enabled
  std::unique_ptr<InertialEstimator> inertial;  // null without tracker.imu.enabled
  // The place descriptor and the database of every keyframe of the run (all origins), which
  // SetKeyframe feeds: for relocalisation (tracker.reloc.enabled) and map reuse (MapReuse); else null.
  std::unique_ptr<PlaceDescriptor> place;
  std::unique_ptr<KeyframeDatabase> places;
  // Threads for the stages' independent jobs, the per-set matching and the map's projection search
  // (tracker.features.parallel on a machine with more than one core; null: serial). Not the
  // extractor's: in pipelined mode the next frame is extracted meanwhile. run_jobs hands jobs to it.
  std::unique_ptr<internal::JobPool> stage_pool;
  RunJobs run_jobs;
  std::shared_ptr<spdlog::logger> log;
  ConstantVelocityModel motion;
  int next_origin_id = 0;
  int origin_id = -1;
  double last_visual_s = 0.0;
  double lost_since_s = 0.0;                          // the loss of tracking behind Relocalising()
  std::map<int, Isometry3> output_alignment;          // per origin: T_output_origin (for origin links)
  std::set<int> linked_origins;                       // origins already linked to an older one
  Isometry3 T_output_origin = Isometry3::Identity();  // output origin <- this origin (gravity alignment)
  // A keyframe the map has not taken in yet, with what its insertion needs as of SetKeyframe.
  struct PendingInsertion {
    KeyframeCandidate candidate;
    int previous_id = -1;
    RotationPrior gyro;
    int frame_index = -1;
    std::optional<RgbdFrame> frame;  // the candidate's frame, for map reuse (tracker.map.reuse)
  };
  std::optional<PendingInsertion> pending_insertion;
};

}  // namespace mmvo
