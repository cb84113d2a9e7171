#include "tracking/map_reuse.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "mmvo/reloc/relocalise.h"
#include "tracking/tracker_state.h"

namespace mmvo {

namespace {

// The database entry laid out as the map's keyframes are (the candidate's point sets), with the
// verified inliers as (anchor feature, candidate feature) pairs.
AnchorKeyframe AnchorOf(const DatabaseKeyframe& e, const KeyframeCandidate& c, const RelocReport& rr) {
  AnchorKeyframe a;
  a.id = e.id;
  a.timestamp_s = e.timestamp_s;
  a.T_origin_kf = e.T_origin_kf;
  a.keyframe_id = c.frame_index;
  const size_t sets = c.features.points.size();
  a.features.points.resize(sets);
  a.points_kf.resize(sets);
  for (size_t s = 0; s < sets; ++s) a.features.points[s].detector = c.features.points[s].detector;
  std::vector<FeatureRef> where(e.points_kf.size());
  for (size_t i = 0; i < e.points_kf.size(); ++i) {
    const int set = i < e.sets.size() ? e.sets[i] : -1;
    if (set < 0 || set >= static_cast<int>(sets) || i >= e.pixels.size()) continue;
    PointFeatures& f = a.features.points[static_cast<size_t>(set)];
    where[i] = {set, static_cast<int>(f.keypoints.size())};
    f.keypoints.emplace_back(e.pixels[i], 0.f, -1.f, 0.f, e.octaves[i]);
    f.descriptors.push_back(e.descriptors.row(static_cast<int>(i)));
    a.points_kf[static_cast<size_t>(set)].push_back(e.points_kf[i]);
  }
  for (const RelocInlier& m : rr.inlier_matches) {
    if (m.point < 0 || m.point >= static_cast<int>(where.size()) || where[m.point].set < 0) continue;
    a.matches.push_back({where[m.point], FeatureRef{m.set, m.feature}});
  }
  return a;
}

// Landmarks among the candidate's map inliers that an anchor in the map observes.
int AnchoredMatches(const LocalMap& map, const KeyframeCandidate& c) {
  int n = 0;
  for (const LandmarkMatch& m : c.map_matches) {
    const Landmark* lm = map.FindLandmark(m.landmark_id);
    if (lm == nullptr) continue;
    for (const LandmarkObservation& o : lm->observations) {
      const MapKeyframe* kf = map.FindKeyframe(o.keyframe_id);
      if (kf != nullptr && kf->anchor) {
        ++n;
        break;
      }
    }
  }
  return n;
}

}  // namespace

std::optional<AnchorKeyframe> FindAnchor(const TrackerState& s, const KeyframeCandidate& c, const RgbdFrame& frame) {
  const MapReuseOptions& o = s.options.map.reuse;
  if (!o.enabled || !s.places || !s.place || !s.mapper || s.origin_id < 0 || c.place.empty()) return std::nullopt;
  // Already tracked against an anchor (covisible with it): the older map holds here; no other.
  if (!c.map_matches.empty() &&
      AnchoredMatches(s.mapper->map(), c) >= o.anchored_share * static_cast<double>(c.map_matches.size())) {
    return std::nullopt;
  }
  RelocQuery q;
  q.features = &c.features;
  q.frame = &frame;
  q.place = c.place;
  q.origins = OriginFilter(s.origin_id);
  for (const auto& [id, kf] : s.mapper->map().keyframes()) q.skip_keyframes.push_back(id);
  q.skip_keyframes.push_back(c.frame_index);
  std::sort(q.skip_keyframes.begin(), q.skip_keyframes.end());
  RelocOptions ro = s.options.reloc;
  ro.min_similarity = o.min_similarity;
  ro.max_candidates = o.max_candidates;
  ro.min_inliers = o.min_inliers;
  const RelocReport rr = Relocalise(ro, *s.places, *s.place, q, s.camera);
  if (!rr.success) {
    if (rr.candidates > 0) s.log->trace("keyframe {}: no anchor for map reuse: {}", c.frame_index, rr.failure);
    return std::nullopt;
  }
  const Isometry3 d = c.T_origin_cam.inverse() * rr.T_origin_cam;
  const double moved_m = d.translation().norm();
  const double turned_deg = RadToDeg(RotationAngle(d));
  if (moved_m > o.max_correction_m || turned_deg > o.max_correction_deg) {
    s.log->debug("keyframe {}: keyframe {} verified at {:.3f} m, {:.2f} deg from its pose: not an anchor",
                 c.frame_index, rr.keyframe_index, moved_m, turned_deg);
    return std::nullopt;
  }
  s.log->debug("keyframe {}: keyframe {} comes back as an anchor ({} inliers, {:.1f} mm, {:.2f} deg from its pose)",
               c.frame_index, rr.keyframe_index, rr.inliers, 1000.0 * moved_m, turned_deg);
  return AnchorOf(s.places->entries()[rr.entry], c, rr);
}

}  // namespace mmvo
