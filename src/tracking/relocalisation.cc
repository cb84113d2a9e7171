#include "tracking/relocalisation.h"

#include <spdlog/spdlog.h>

#include "tracking/tracker_state.h"

namespace mmvo {

DatabaseKeyframe DatabaseKeyframeOf(const KeyframeCandidate& c, int origin) {
  DatabaseKeyframe e;
  e.id = c.frame_index;
  e.origin = origin;
  e.timestamp_s = c.timestamp_s;
  e.T_origin_kf = c.T_origin_cam;
  e.place = c.place;
  int rows = 0;
  int cols = -1, type = -1;
  for (size_t s = 0; s < c.features.points.size(); ++s) {
    const cv::Mat& d = c.features.points[s].descriptors;
    if (d.empty()) continue;
    if (cols < 0) {
      cols = d.cols;
      type = d.type();
    }
    if (d.cols != cols || d.type() != type) continue;  // one descriptor type per database entry
    for (const Vec3& p : c.points[s]) rows += p.z() > 0.0 ? 1 : 0;
  }
  if (rows == 0) return e;
  e.descriptors.create(rows, cols, type);
  e.points_kf.reserve(rows);
  e.octaves.reserve(rows);
  e.sets.reserve(rows);
  e.pixels.reserve(rows);
  int row = 0;
  for (size_t s = 0; s < c.features.points.size(); ++s) {
    const PointFeatures& set = c.features.points[s];
    if (set.descriptors.empty() || set.descriptors.cols != cols || set.descriptors.type() != type) continue;
    for (size_t i = 0; i < set.keypoints.size(); ++i) {
      if (c.points[s][i].z() <= 0.0) continue;
      set.descriptors.row(static_cast<int>(i)).copyTo(e.descriptors.row(row++));
      e.points_kf.push_back(c.points[s][i]);
      e.octaves.push_back(set.keypoints[i].octave);
      e.sets.push_back(static_cast<int>(s));
      e.pixels.push_back(set.keypoints[i].pt);
    }
  }
  return e;
}

bool WantsRelocalisation(const TrackerState& s, TrackingState state) {
  if (!s.options.reloc.enabled || !s.places || s.origin_id < 0 || state == TrackingState::kTracking) return false;
  return state == TrackingState::kLost || s.options.reloc.while_predicted;
}

RelocReport RelocaliseFrame(TrackerState* s, const RgbdFrame& frame, const FrameFeatures& features,
                            const cv::Mat& place, const std::optional<Isometry3>& predicted, FrameResult* r) {
  RelocQuery q;
  q.features = &features;
  q.frame = &frame;
  q.place = place;
  q.origins = OriginFilter(s->origin_id);
  const RelocReport rr = Relocalise(s->options.reloc, *s->places, *s->place, q, s->camera);
  r->reloc_attempted = true;
  r->reloc_candidates = rr.candidates;
  r->stage_ms["reloc"] += rr.ms;
  if (rr.success) {
    s->places->CountUse(rr.entry);
    // The frame becomes the keyframe (Resume). Near the prediction the motion history and the IMU
    // stay (a short failure the prior bridged); after a jump they start again.
    bool near = false;
    if (predicted) {
      const Isometry3 d = predicted->inverse() * rr.T_origin_cam;
      near = d.translation().norm() < 0.1 && RotationAngle(d) < DegToRad(10.0);
    }
    if (near) {
      s->keyframes.Clear();
    } else {
      s->LoseTracking(frame.timestamp_s);
    }
    r->relocalised = true;
    r->reloc_keyframe_index = rr.keyframe_index;
    s->log->info("frame {} (t={:.3f}): relocalised in origin {} against keyframe {} ({} inliers, {} candidates)",
                 frame.index, frame.timestamp_s, rr.origin, rr.keyframe_index, rr.inliers, rr.candidates);
    return rr;
  }
  s->log->debug("frame {}: relocalisation failed: {}", frame.index, rr.failure);
  if (s->Relocalising() && frame.timestamp_s - s->lost_since_s >= s->options.reloc.max_wait_s) {
    s->log->warn("frame {} (t={:.3f}): not relocalised {:.2f} s after the loss of tracking; a new origin starts",
                 frame.index, frame.timestamp_s, frame.timestamp_s - s->lost_since_s);
    s->ResetOrigin();
  }
  return rr;
}

bool WantsOriginLink(const TrackerState& s, const FrameResult& r, TrackingState state) {
  if (!s.options.reloc.enabled || !s.places || state != TrackingState::kTracking || !r.is_keyframe ||
      s.origin_id <= 0) {
    return false;
  }
  return !s.linked_origins.count(s.origin_id) && s.keyframes.keyframe() &&
         s.keyframes.keyframe()->frame_index == r.frame_index;
}

void LinkOrigin(TrackerState* s, const RgbdFrame& frame, const cv::Mat& place, const Isometry3& T_origin_cam,
                FrameResult* r) {
  RelocQuery q;
  q.features = &s->keyframes.keyframe()->features;
  q.frame = &frame;
  q.place = place;
  q.origins = OriginFilter(-1, s->origin_id);
  const RelocReport rr = Relocalise(s->options.reloc, *s->places, *s->place, q, s->camera);
  r->stage_ms["reloc"] += rr.ms;
  if (!rr.success) {
    s->log->debug("frame {}: no link of origin {} to an older one: {}", frame.index, s->origin_id, rr.failure);
    return;
  }
  const auto align = s->output_alignment.find(rr.origin);
  const Isometry3 T_outA_cam =
      (align != s->output_alignment.end() ? align->second : Isometry3::Identity()) * rr.T_origin_cam;
  const Isometry3 T_outB_cam = s->T_output_origin * T_origin_cam;
  OriginLink link;
  link.from_origin = s->origin_id;
  link.to_origin = rr.origin;
  link.frame_index = frame.index;
  link.timestamp_s = frame.timestamp_s;
  link.keyframe_index = rr.keyframe_index;
  link.inliers = rr.inliers;
  link.T_to_from = T_outA_cam * T_outB_cam.inverse();
  // T_cam_A = exp(xi) T_cam_A_est gives T_A_B = T_A_B_est * exp(-Ad(T_outB_cam) xi).
  Eigen::Matrix<double, 6, 6> Ad = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d R = T_outB_cam.rotation();
  const Vec3 t = T_outB_cam.translation();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = Skew(t) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  link.covariance = Ad * rr.covariance_cam * Ad.transpose();
  r->link = link;
  s->places->CountUse(rr.entry);
  s->linked_origins.insert(s->origin_id);
  s->log->info("frame {} (t={:.3f}): origin {} linked to origin {} (keyframe {}, {} inliers)", frame.index,
               frame.timestamp_s, link.from_origin, link.to_origin, rr.keyframe_index, rr.inliers);
}

}  // namespace mmvo
