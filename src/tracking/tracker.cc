#include "mmvo/tracking/tracker.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "mmvo/core/timing.h"
#include "tracking/budget_controller.h"
#include "tracking/budget_feedback.h"
#include "tracking/frame_extraction.h"
#include "tracking/relocalisation.h"
#include "tracking/tracker_state.h"

namespace mmvo {

namespace {

// A frame's result before tracking: what extraction found and planned.
FrameResult StartResult(PreparedFrame* p) {
  FrameResult r;
  r.frame_index = p->frame.index;
  r.timestamp_s = p->frame.timestamp_s;
  r.stage_ms = p->stage_ms;
  r.stages_run = std::move(p->stages_run);
  r.feature_scale = p->feature_scale;
  r.budget_ms = p->budget_ms;
  r.num_features = p->features.NumPoints();
  r.num_lines = p->features.NumLines();
  for (const auto& set : p->features.points) {
    r.features_by_detector[set.detector] += static_cast<int>(set.keypoints.size());
    r.num_size_fallbacks += static_cast<int>(std::count(set.size_fallback.begin(), set.size_fallback.end(), 1));
  }
  for (const auto& set : p->features.lines)
    r.features_by_detector[set.detector] += static_cast<int>(set.keylines.size());
  return r;
}

void RecordCounts(const KeyframeEstimate& e, FrameResult* r) {
  r->num_matches = e.num_matches;
  r->num_line_matches = e.num_line_matches;
  r->num_correspondences = e.num_correspondences;
  r->num_line_correspondences = e.num_line_correspondences;
  r->num_inliers = e.num_inliers;
  r->inlier_rmse_px = e.inlier_rmse_px;
  r->useful_by_detector = e.useful_by_detector;
}

// The frame's pose as the steps hand it on (in the tracker's own origin frame).
struct FramePose {
  TrackingState state = TrackingState::kLost;
  Isometry3 T_origin_cam = Isometry3::Identity();
  Isometry3 T_keyframe_cam = Isometry3::Identity();
};

// Frame -> keyframe, retried against the newest tracked frame when the keyframe no longer overlaps
// enough (the selector's a-posteriori choice had no chance to happen yet); then the loss of
// tracking. Counts and times into `r`.
FramePose TrackKeyframeStep(TrackerState* s, const RgbdFrame& frame, const FrameFeatures& features, bool imu_covered,
                            TrackerState::Attempt* a, MapInsertion* inserted, FrameResult* r) {
  FramePose pose;
  *a = s->TrackKeyframe(frame, features, imu_covered);
  const std::optional<KeyframeCandidate>& last = s->keyframes.last_tracked();
  if (!a->estimate.ok && s->options.loss.retry_last_tracked && last &&
      last->frame_index > s->keyframes.keyframe()->frame_index) {
    const KeyframeCandidate fallback = *last;
    *inserted += s->SetKeyframe(fallback, fallback.correspondences, frame.index);
    s->log->debug("frame {}: {}; retrying against frame {}", frame.index, a->estimate.failure, fallback.frame_index);
    const TrackerState::Attempt first = *a;
    *a = s->TrackKeyframe(frame, features, imu_covered);
    a->prior.from_imu |= first.prior.from_imu;
    a->prior.full |= first.prior.full;
    a->estimate.matching_ms += first.estimate.matching_ms;  // both attempts
    a->estimate.scoring_ms += first.estimate.scoring_ms;
    a->estimate.motion_ms += first.estimate.motion_ms;
    r->new_keyframe_index = fallback.frame_index;
  }
  const KeyframeEstimate& e = a->estimate;
  RecordCounts(e, r);
  r->stage_ms["matching"] = e.matching_ms;
  r->stage_ms["scoring"] = e.scoring_ms;
  r->stage_ms["motion"] = e.motion_ms;
  r->imu_prior = a->prior.from_imu;
  r->imu_full = a->prior.full;
  r->keyframe_index = s->keyframes.keyframe()->frame_index;
  if (e.ok) {
    pose.state = TrackingState::kTracking;
    pose.T_keyframe_cam = e.T_cam_kf.inverse();
    pose.T_origin_cam = a->T_origin_kf * pose.T_keyframe_cam;
    r->covariance_cam = e.covariance;
    s->last_visual_s = frame.timestamp_s;
    return pose;
  }
  s->log->debug("frame {}: {}", frame.index, e.failure);
  pose.state = TrackingState::kPredicted;
  pose.T_origin_cam = a->prior.T_origin_pred;
  pose.T_keyframe_cam = a->T_origin_kf.inverse() * a->prior.T_origin_pred;
  // With the IMU bridging every frame since the last visual pose, prediction may last longer.
  const double max_predicted_s = imu_covered && s->inertial->BridgedSinceVisual()
                                     ? std::max(s->options.imu.max_predicted_s, s->options.loss.max_predicted_s)
                                     : s->options.loss.max_predicted_s;
  if (frame.timestamp_s - s->last_visual_s > max_predicted_s) {
    s->log->warn("frame {} (t={:.3f}): loss of tracking after {:.2f} s without a visual pose", frame.index,
                 frame.timestamp_s, frame.timestamp_s - s->last_visual_s);
    // With relocalisation the origin and its map wait for the camera to come back (relocalisation.h).
    if (s->options.reloc.enabled) {
      s->LoseTracking(frame.timestamp_s);
    } else {
      s->ResetOrigin();
    }
    // No pose: should this frame anchor the next origin, it does so at that origin's identity.
    pose = FramePose{TrackingState::kLost};
    r->loss_event = true;
  }
  return pose;
}

// A frame that was tracked, or that may anchor a new origin: its depth back-projection, tracking
// against the local map, then a new origin or the keyframe selection. Returns the time of the
// map tracking [ms]; keyframe insertions into `inserted`.
double MapAndKeyframeStep(TrackerState* s, const RgbdFrame& frame, FrameFeatures* features, const cv::Mat& place,
                          const TrackerState::Attempt& a, FramePose* pose, MapInsertion* inserted, FrameResult* r) {
  double map_ms = 0.0;
  if (s->Relocalising() && !r->relocalised) return map_ms;  // lost, waiting to relocalise
  KeyframeCandidate current;
  current.place = place;
  current.frame_index = frame.index;
  current.timestamp_s = frame.timestamp_s;
  current.points = BackProjectFeatures(*features, frame, s->camera, s->options.depth,
                                       s->options.scoring.fef2.map_fallback_sizes, &current.num_valid_points);
  if (s->mapper && s->keyframes.keyframe()) {
    const MapTrackInput in{features,
                           &current.points,
                           &a.estimate,
                           pose->T_origin_cam,
                           s->keyframes.keyframe()->frame_index,
                           s->CurrentKeyframePose(),
                           a.prior.rotation,
                           frame.index,
                           &s->run_jobs};
    MapTrackResult m = TrackAgainstMap(s->mapper.get(), in, s->log.get());
    r->num_map_in_view = m.num_in_view;
    map_ms = m.ms;
    if (m.refined) {
      r->num_map_matches = static_cast<int>(m.inliers.size());
      pose->T_origin_cam = m.T_origin_cam;
      pose->T_keyframe_cam = in.T_origin_kf.inverse() * m.T_origin_cam;
      current.map_matches = std::move(m.inliers);
    }
  }
  current.T_origin_cam = pose->T_origin_cam;
  current.correspondences = a.estimate.num_correspondences;
  int num_lines3 = 0;
  if (s->options.cme.enabled)
    current.lines = BackProjectLines(*features, frame, s->camera, s->options.depth, &num_lines3);
  current.features = std::move(*features);
  const bool can_anchor = current.num_valid_points >= s->options.loss.min_keyframe_points;
  if (!s->keyframes.keyframe()) {
    if (!can_anchor) return map_ms;
    if (s->Relocalising()) {
      s->Resume(current, r);  // relocalised: the frame continues its origin as its keyframe
      return map_ms;
    }
    // Start (or restart after a loss) a coordinate origin at this frame.
    s->StartOrigin(current, r);
    *pose = FramePose{TrackingState::kTracking};
    return map_ms;
  }
  if (can_anchor) s->keyframes.SetLastTracked(current);
  const KeyframeObservation obs{frame.index,
                                a.estimate.num_correspondences,
                                a.estimate.num_inliers,
                                s->keyframes.keyframe()->num_valid_points,
                                true,
                                can_anchor};
  if (const auto choice = s->keyframes.Select(obs, current)) {
    const KeyframeCandidate& chosen = choice->is_current ? current : choice->earlier;
    s->SetKeyframe(chosen, chosen.correspondences, frame.index, /*defer=*/true, choice->is_current ? &frame : nullptr);
    r->is_keyframe = choice->is_current;
    r->new_keyframe_index = choice->frame_index;
    s->log->debug("frame {}: frame {} becomes the keyframe ({})", frame.index, choice->frame_index, choice->reason);
  }
  return map_ms;
}

}  // namespace

Tracker::Tracker(const TrackerOptions& options, const PinholeCamera& camera) {
  options.Validate();
  if (options.budget_ms != 0.0) {
    std::vector<std::string> anchors = options.map.enabled ? options.map.detectors : std::vector<std::string>{};
    budget_ = std::make_unique<BudgetController>(options.budget, options.budget_ms, options.features, anchors,
                                                 camera.width() * camera.height());
  }
  extraction_ = std::make_unique<FrameExtraction>(options, camera);
  state_ = std::make_unique<TrackerState>(options, camera, extraction_->extracting());
}

Tracker::~Tracker() = default;

void Tracker::Reset() {
  state_->ResetOrigin();
  extraction_->Reset();
}

void Tracker::AddImu(const ImuSample& sample) {
  if (state_->inertial) state_->inertial->AddSample(sample);
}

const TrackerOptions& Tracker::options() const { return state_->options; }
double Tracker::ImuTimeOffsetS() const { return state_->options.imu.time_offset_s; }
ImuStatus Tracker::Imu() const { return state_->inertial ? state_->inertial->Status() : ImuStatus{}; }

void Tracker::SetConcurrentMapping(bool concurrent) {
  if (state_->mapper) state_->mapper->SetBackground(concurrent);
}

void Tracker::SetRealtime(bool realtime) {
  if (budget_) budget_->SetMeasuredClock(realtime);
}

void Tracker::ObserveLatency(double latency_ms) {
  if (budget_) budget_->ObserveLatency(latency_ms);
}

void Tracker::FinishFrame(FrameResult* r) {
  TrackerState& s = *state_;
  if (!s.pending_insertion) return;
  const MapInsertion m = s.InsertPending();
  r->stage_ms["map"] += m.insert_ms;
  if (m.anchor_keyframe >= 0) r->map_anchor_keyframe = m.anchor_keyframe;
  if (m.ba_ms > 0.0) r->stage_ms["ba"] += m.ba_ms;
  r->stage_ms["total"] += m.insert_ms + m.ba_ms;
  r->ba_in_flight = s.mapper->SolveRunning();
}

void Tracker::FinishMapping() {
  state_->InsertPending();
  if (state_->mapper) state_->ApplyMapUpdate(state_->mapper->Finish());
}

std::vector<KeyframePose> Tracker::KeyframePoses() const { return state_->keyframes.log(); }
FrameResult Tracker::Track(const RgbdFrame& frame) { return Track(Prepare(frame)); }
void Tracker::WarmUp() { extraction_->WarmUp(); }
PreparedFrame Tracker::Prepare(const RgbdFrame& frame) { return extraction_->Prepare(frame, budget_.get()); }

FrameResult Tracker::Track(PreparedFrame prepared) {
  TrackerState& s = *state_;
  const RgbdFrame& frame = prepared.frame;
  FrameFeatures& features = prepared.features;
  const Stopwatch total;
  FrameResult r = StartResult(&prepared);
  MapInsertion inserted;  // this frame's keyframe insertions
  // The last frame's keyframe, if FinishFrame did not insert it (before anything reads the map).
  inserted += s.InsertPending();

  s.TakeMapUpdate(&r);
  s.CompensateShutter(frame, &features);
  Stopwatch imu_sw;  // the IMU's own work: preintegration, bias and gravity updates
  const bool imu_covered = s.inertial && s.inertial->BeginFrame(frame.timestamp_s);
  double imu_ms = s.inertial ? imu_sw.ElapsedMs() : 0.0;
  FramePose pose;
  TrackerState::Attempt attempt;
  // The frame's place descriptor: the relocalisation query, and a keyframe's database entry.
  cv::Mat place;
  if (s.place) {
    const Stopwatch place_sw;
    place = s.place->Describe(frame.color);
    r.stage_ms["reloc"] = place_sw.ElapsedMs();  // with the attempts below, if any
  }
  if (s.keyframes.keyframe()) pose = TrackKeyframeStep(&s, frame, features, imu_covered, &attempt, &inserted, &r);
  if (WantsRelocalisation(s, pose.state)) {
    const std::optional<Isometry3> predicted =
        pose.state == TrackingState::kPredicted ? std::optional<Isometry3>(pose.T_origin_cam) : std::nullopt;
    const RelocReport rr = RelocaliseFrame(&s, frame, features, place, predicted, &r);
    if (rr.success) pose = FramePose{TrackingState::kTracking, rr.T_origin_cam, Isometry3::Identity()};
  }

  const Stopwatch sw;
  double map_ms = 0.0;
  const MapInsertion before = inserted;
  if (!s.keyframes.keyframe() || pose.state == TrackingState::kTracking) {
    map_ms = MapAndKeyframeStep(&s, frame, &features, place, attempt, &pose, &inserted, &r);
  }
  // Map insertion and inline bundle adjustment are stages of their own, not keyframe selection.
  r.stage_ms["keyframe"] =
      sw.ElapsedMs() - map_ms - (inserted.insert_ms + inserted.ba_ms - before.insert_ms - before.ba_ms);
  if (WantsOriginLink(s, r, pose.state)) LinkOrigin(&s, frame, place, pose.T_origin_cam, &r);
  if (s.mapper) {
    r.map_anchor_keyframe = inserted.anchor_keyframe;
    r.stage_ms["map"] = map_ms + inserted.insert_ms;
    if (inserted.ba_ms > 0.0) r.stage_ms["ba"] = inserted.ba_ms;
  }

  // The frame's pose into the motion model and the IMU, then out.
  const bool has_pose = s.origin_id >= 0 && pose.state != TrackingState::kLost;
  if (has_pose) s.motion.Add(frame.timestamp_s, pose.T_origin_cam);
  if (has_pose && s.inertial) {
    imu_sw.Restart();
    s.inertial->EndFrame(frame.timestamp_s, pose.T_origin_cam, pose.state == TrackingState::kTracking);
    imu_ms += imu_sw.ElapsedMs();
  }
  if (s.inertial) r.stage_ms["imu"] = imu_ms;
  if (s.mapper) r.ba_in_flight = s.mapper->SolveRunning();
  if (s.places) {
    r.reloc_database_keyframes = static_cast<int>(s.places->size());
    r.reloc_database_mb = s.places->Bytes() / (1024.0 * 1024.0);
  }
  r.state = pose.state;
  r.origin_id = has_pose ? s.origin_id : -1;
  r.T_keyframe_cam = pose.T_keyframe_cam;
  // Output in the gravity-aligned origin, if asked for (the tracker's own state stays unaligned).
  r.T_origin_cam = has_pose ? s.T_output_origin * pose.T_origin_cam : pose.T_origin_cam;
  // End to end, extraction included (measured in Prepare, possibly on another thread).
  r.stage_ms["total"] = total.ElapsedMs() + r.stage_ms["extraction"];
  r.stage_ms["pose"] = r.stage_ms["total"];  // FinishFrame adds the keyframe's insertion to total
  if (budget_) {
    budget_->Observe(BudgetFeedbackOf(r, budget_->StageNames(), budget_->NumPointStages(),
                                      attempt.estimate.keyframe_had, s.options.features.descriptor,
                                      s.options.features.line_descriptor));
  }
  return r;
}

}  // namespace mmvo
