#include "tracking/map_stage.h"

#include <spdlog/spdlog.h>

#include "mmvo/core/timing.h"

namespace mmvo {

MapTrackResult TrackAgainstMap(LocalMapper* mapper, const MapTrackInput& in, spdlog::logger* log) {
  const Stopwatch sw;
  MapTrackResult out;
  out.T_origin_cam = in.T_origin_cam;
  MapTrackingInput m;
  m.features = in.features;
  m.points_cam = in.points_cam;
  m.T_origin_cam = in.T_origin_cam;
  m.covariance = in.estimate->covariance;
  m.reference_keyframe = in.keyframe_index;
  m.rotation_prior = in.rotation_prior;
  m.run_jobs = in.run_jobs;
  for (LineCorrespondence l : in.estimate->lines) {
    l.start_source = in.T_origin_kf * l.start_source;
    l.end_source = in.T_origin_kf * l.end_source;
    m.lines.push_back(l);
  }
  MapTrackingReport report;
  const bool ok = mapper->Track(m, &report);
  out.num_in_view = static_cast<int>(report.in_view.size());
  if (!ok) {
    log->debug("frame {}: kept the keyframe pose: {}", in.frame_index, report.failure);
    out.ms = sw.ElapsedMs();
    return out;
  }
  log->debug("frame {}: map: {} local keyframes, {} landmarks, {} in view, {} matched, {} inliers, moved {:.1f} mm",
             in.frame_index, report.num_local_keyframes, report.num_local_landmarks, report.in_view.size(),
             report.num_candidates, report.inliers.size(),
             1000.0 * (report.T_origin_cam.translation() - in.T_origin_cam.translation()).norm());
  if (m.rotation_prior.enabled && log->should_log(spdlog::level::debug)) {
    log->debug(
        "frame {}: map refinement {:.3f} deg from the IMU rotation prior", in.frame_index,
        RadToDeg(
            LogSO3(report.T_origin_cam.linear().transpose() * m.rotation_prior.R_target_source.transpose()).norm()));
  }
  out.refined = true;
  out.T_origin_cam = report.T_origin_cam;
  out.inliers = std::move(report.inliers);
  out.ms = sw.ElapsedMs();
  return out;
}

MapInsertion AddKeyframeToMap(LocalMapper* mapper, const KeyframeCandidate& c, int previous_id,
                              const RotationPrior& gyro, int frame_index, spdlog::logger* log,
                              const AnchorKeyframe* anchor) {
  const Stopwatch sw;
  NewKeyframe kf;
  kf.id = c.frame_index;
  kf.timestamp_s = c.timestamp_s;
  kf.T_origin_kf = c.T_origin_cam;
  kf.features = &c.features;
  kf.points_kf = &c.points;
  kf.matches = c.map_matches;
  if (previous_id >= 0 && gyro.enabled) {
    kf.gyro_from = previous_id;
    kf.gyro = gyro;
  }
  KeyframeInsertionReport report;
  MapInsertion times;
  AnchorInsertionReport ar;
  times.ba_ms = mapper->AddKeyframe(kf, &report, anchor, &ar);
  times.insert_ms = sw.ElapsedMs() - times.ba_ms;
  log->debug("frame {}: keyframe {} into the map: {} associated, {} new, {} fused, {} culled; {} landmarks",
             frame_index, c.frame_index, report.associated, report.created, report.fused, report.culled,
             mapper->map().landmarks().size());
  if (ar.added) {
    times.anchor_keyframe = anchor->id;
    log->debug(
        "frame {}: keyframe {} back into the map as an anchor: {} landmarks merged, {} associated, {} new, "
        "{} fused",
        frame_index, anchor->id, ar.merged, ar.associated, ar.created, ar.fused);
  }
  return times;
}

}  // namespace mmvo
