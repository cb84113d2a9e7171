#include "tracking/tracker_state.h"

#include <spdlog/spdlog.h>

#include "mmvo/core/logging.h"
#include "mmvo/core/timing.h"
#include "mmvo/tracking/scoring.h"
#include "tracking/map_reuse.h"
#include "tracking/relocalisation.h"
#include "tracking/rolling_shutter.h"

namespace mmvo {

namespace {

std::unique_ptr<LocalMapper> MakeMapper(const TrackerOptions& o, const PinholeCamera& camera,
                                        const std::atomic<int>* extracting) {
  if (!o.map.enabled) return nullptr;
  return std::make_unique<LocalMapper>(o.map, o.cme, PyramidScale{o.features.orb.scale_factor, o.features.orb.levels},
                                       camera, extracting);
}

// One thread per core, at most one per set (point detectors and line detectors).
std::unique_ptr<internal::JobPool> MakeStagePool(const TrackerOptions& o) {
  const int sets = static_cast<int>(o.features.detectors.size() + o.features.line_detectors.size());
  const int threads = internal::JobPool::ThreadsFor(sets);
  if (!o.features.parallel || threads < 2) return nullptr;
  return std::make_unique<internal::JobPool>(threads);
}

}  // namespace

bool MapReuse(const TrackerOptions& o) { return o.map.enabled && o.map.reuse.enabled; }

MapInsertion& operator+=(MapInsertion& a, const MapInsertion& b) {
  a.insert_ms += b.insert_ms;
  a.ba_ms += b.ba_ms;
  if (b.anchor_keyframe >= 0) a.anchor_keyframe = b.anchor_keyframe;
  return a;
}

TrackerState::TrackerState(const TrackerOptions& o, const PinholeCamera& c, const std::atomic<int>* extracting)
    : options(o),
      camera(c),
      scorer(CreateScorer(o.scoring, c.width(), c.height())),
      keyframes(o),
      mapper(MakeMapper(o, c, extracting)),
      inertial(o.imu.enabled ? std::make_unique<InertialEstimator>(o.imu) : nullptr),
      place(o.reloc.enabled || MapReuse(o) ? CreatePlaceDescriptor(o.reloc.place) : nullptr),
      places(o.reloc.enabled || MapReuse(o) ? std::make_unique<KeyframeDatabase>(o.reloc.max_memory_mb) : nullptr),
      stage_pool(MakeStagePool(o)),
      log(Logger("tracker")) {
  if (stage_pool) {
    run_jobs = [pool = stage_pool.get()](size_t n, const std::function<void(size_t)>& fn) { pool->Run(n, fn); };
  }
}

TrackerState::Attempt TrackerState::TrackKeyframe(const RgbdFrame& frame, const FrameFeatures& features,
                                                  bool imu_covered) const {
  const Keyframe& kf = *keyframes.keyframe();
  Attempt a;
  a.T_origin_kf = CurrentKeyframePose();
  a.prior = FramePrior(inertial.get(), imu_covered, options.imu, motion.Predict(frame.timestamp_s), kf.timestamp_s,
                       a.T_origin_kf, frame.timestamp_s);
  const KeyframeTrackingInput in{
      &kf, a.T_origin_kf, &frame, &features, a.prior.T_origin_pred, a.prior.rotation, mapper != nullptr, &run_jobs};
  a.estimate = TrackAgainstKeyframe(in, options, camera, scorer.get(), log.get());
  return a;
}

Isometry3 TrackerState::CurrentKeyframePose() const {
  Isometry3 T = keyframes.keyframe()->T_origin_kf;
  if (mapper) mapper->KeyframePose(keyframes.keyframe()->frame_index, &T);
  return T;
}

MapInsertion TrackerState::SetKeyframe(const KeyframeCandidate& c, int correspondences_to_previous, int frame_index,
                                       bool defer, const RgbdFrame* frame) {
  const std::shared_ptr<const Keyframe> previous =
      keyframes.SetKeyframe(c, correspondences_to_previous, origin_id, T_output_origin);
  if (places) places->Add(DatabaseKeyframeOf(c, origin_id));
  if (!mapper) return {};
  // The gyro prior as of now: the IMU moves on before a deferred insertion runs.
  const RotationPrior gyro =
      previous ? GyroRotationPrior(inertial.get(), options.imu, previous->timestamp_s, c.timestamp_s) : RotationPrior{};
  const int previous_id = previous ? previous->frame_index : -1;
  if (defer) {
    pending_insertion = PendingInsertion{c, previous_id, gyro, frame_index, std::nullopt};
    if (frame != nullptr && MapReuse(options)) pending_insertion->frame = *frame;
    return {};
  }
  return AddKeyframeToMap(mapper.get(), c, previous_id, gyro, frame_index, log.get());
}

MapInsertion TrackerState::InsertPending() {
  if (!pending_insertion) return {};
  const PendingInsertion p = std::move(*pending_insertion);
  pending_insertion.reset();
  // Map reuse: an older keyframe at its place comes back with it (off the frame's pose path: the
  // insertion runs once the frame's pose is out).
  const Stopwatch sw;
  const std::optional<AnchorKeyframe> anchor = p.frame ? FindAnchor(*this, p.candidate, *p.frame) : std::nullopt;
  const double reuse_ms = sw.ElapsedMs();
  MapInsertion m = AddKeyframeToMap(mapper.get(), p.candidate, p.previous_id, p.gyro, p.frame_index, log.get(),
                                    anchor ? &*anchor : nullptr);
  m.insert_ms += reuse_ms;
  return m;
}

void TrackerState::ApplyMapUpdate(const MapOptimisationUpdate& u) {
  if (!u.applied) return;
  const auto pose_of = [&](int id, Isometry3* T) { return mapper->KeyframePose(id, T); };
  if (places) {
    for (const auto& [id, delta] : u.corrections) {
      Isometry3 T;
      if (pose_of(id, &T)) places->SetPose(origin_id, id, T);
    }
  }
  const std::optional<Isometry3> delta = keyframes.ApplyCorrections(u.corrections, pose_of, T_output_origin);
  if (!delta) return;
  motion.Transform(*delta);
  if (inertial) inertial->Transform(*delta);
}

void TrackerState::TakeMapUpdate(FrameResult* r) {
  if (!mapper) return;
  const MapOptimisationUpdate u = mapper->TakeOptimisation();
  ApplyMapUpdate(u);
  r->ba_applied = u.applied;
  if (u.applied) {
    r->ba_solve_ms = u.solve_ms;
    r->ba_cpu_ms = u.cpu_ms;
  }
}

void TrackerState::CompensateShutter(const RgbdFrame& frame, FrameFeatures* features) const {
  if (!options.rolling_shutter || !camera.HasRollingShutter() || !keyframes.keyframe() || !motion.HasVelocity()) {
    return;
  }
  CameraRates rates;
  motion.BodyVelocity(&rates.angular_rad_s, &rates.linear_m_s);
  const RollingShutterReport rs = CompensateRollingShutter(camera, rates, frame, options.depth, features);
  log->trace("frame {}: rolling shutter: {} observations moved, mean {:.2f} px, max {:.2f} px", frame.index, rs.moved,
             rs.mean_shift_px, rs.max_shift_px);
}

void TrackerState::ResetOrigin() {
  pending_insertion.reset();
  keyframes.Clear();
  motion.Reset();
  if (mapper) mapper->Reset();      // a new origin starts an empty map
  if (inertial) inertial->Reset();  // and forgets poses, velocity and gravity of the last one
  origin_id = -1;
}

void TrackerState::LoseTracking(double timestamp_s) {
  keyframes.Clear();
  motion.Reset();
  if (inertial) inertial->Reset();
  lost_since_s = timestamp_s;
}

void TrackerState::Resume(const KeyframeCandidate& c, FrameResult* r) {
  SetKeyframe(c, -1, c.frame_index, /*defer=*/true);
  keyframes.SetLastTracked(c);
  last_visual_s = c.timestamp_s;
  r->is_keyframe = true;
  r->new_keyframe_index = c.frame_index;
  r->keyframe_index = c.frame_index;
}

void TrackerState::StartOrigin(const KeyframeCandidate& c, FrameResult* r) {
  ResetOrigin();
  origin_id = next_origin_id++;
  T_output_origin = OutputAlignment(inertial.get(), options.imu, c.timestamp_s, c.frame_index, origin_id, log.get());
  output_alignment[origin_id] = T_output_origin;
  SetKeyframe(c, -1, c.frame_index, /*defer=*/true);
  keyframes.SetLastTracked(c);
  last_visual_s = c.timestamp_s;
  r->new_origin = true;
  r->is_keyframe = true;
  r->new_keyframe_index = c.frame_index;
  r->keyframe_index = c.frame_index;
  log->info("frame {} (t={:.3f}): origin {} anchored with {} depth-valid features", c.frame_index, c.timestamp_s,
            origin_id, c.num_valid_points);
}

}  // namespace mmvo
