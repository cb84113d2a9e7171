// The window problem taken from the map, and the result put back.
#include <algorithm>
#include <cmath>
#include <set>

#include "mmvo/estimation/observation.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {

BaProblem BuildWindowProblem(const LocalMap& map, const PinholeCamera& camera) {
  BaProblem p;
  p.focal_px = 0.5 * (camera.options().fx + camera.options().fy);
  const auto& keyframes = map.keyframes();
  if (keyframes.empty()) return p;
  p.newest_keyframe = keyframes.rbegin()->first;
  std::vector<int> window;
  for (auto it = keyframes.rbegin();
       it != keyframes.rend() && static_cast<int>(window.size()) < map.options().ba.window_keyframes; ++it) {
    window.push_back(it->first);
  }
  std::sort(window.begin(), window.end());
  std::set<int> fixed;
  for (const Landmark* lm : map.LandmarksOf(window)) {
    if (lm->observations.size() < 2) continue;
    p.landmarks[lm->id] = lm->p_origin;
    for (const LandmarkObservation& o : lm->observations) {
      const MapKeyframe& kf = keyframes.at(o.keyframe_id);
      if (!std::binary_search(window.begin(), window.end(), o.keyframe_id)) fixed.insert(o.keyframe_id);
      p.T_origin_kf[o.keyframe_id] = kf.T_origin_kf;
      const cv::KeyPoint& k = kf.features.points[o.feature.set].keypoints[o.feature.feature];
      BaObservation b;
      b.keyframe_id = o.keyframe_id;
      b.landmark_id = lm->id;
      b.normalised = kf.normalised[o.feature.set][o.feature.feature];
      b.inv_sigma = 1.0 / OctaveSigmaPx(map.pyramid().scale_factor, k.octave);
      b.depth_m = kf.points_kf[o.feature.set][o.feature.feature].z();
      p.observations.push_back(b);
    }
  }
  for (const int id : window) {
    const MapKeyframe& kf = keyframes.at(id);
    if (kf.gyro_from < 0 || !p.T_origin_kf.count(id) || !p.T_origin_kf.count(kf.gyro_from)) continue;
    p.rotation_priors.push_back({kf.gyro_from, id, kf.gyro});
  }
  // The gauge: without an outside observer, the oldest window keyframe holds it.
  if (fixed.empty() && !p.T_origin_kf.empty()) fixed.insert(p.T_origin_kf.begin()->first);
  p.fixed.assign(fixed.begin(), fixed.end());
  return p;
}

std::map<int, Isometry3> ApplyWindowResult(const BaResult& result, LocalMap* map) {
  std::map<int, Isometry3> corrections;
  if (!result.success) return corrections;
  for (const auto& [id, T] : result.T_origin_kf) {
    const MapKeyframe* kf = map->FindKeyframe(id);
    if (kf == nullptr) continue;
    corrections[id] = T * kf->T_origin_kf.inverse();
    map->SetKeyframePose(id, T);
  }
  // Keyframes made while the solve ran were placed relative to the newest window keyframe.
  const auto newest = corrections.find(result.newest_keyframe);
  if (newest != corrections.end()) {
    const Isometry3 delta = newest->second;
    for (const auto& [id, kf] : map->keyframes()) {
      if (id <= result.newest_keyframe) continue;
      corrections[id] = delta;
      map->SetKeyframePose(id, delta * kf.T_origin_kf);
    }
  }
  std::vector<int> moved;
  for (const auto& [id, lm] : map->landmarks()) {
    const auto solved = result.landmarks.find(id);
    if (solved != result.landmarks.end()) {
      moved.push_back(id);
      continue;
    }
    if (lm.observations.empty()) continue;
    const auto c = corrections.find(lm.observations.front().keyframe_id);
    if (c != corrections.end()) moved.push_back(id);
  }
  for (const int id : moved) {
    const Landmark& lm = *map->FindLandmark(id);
    const auto solved = result.landmarks.find(id);
    const Vec3 p = solved != result.landmarks.end() ? solved->second
                                                    : corrections.at(lm.observations.front().keyframe_id) * lm.p_origin;
    map->SetLandmarkPosition(id, p);
  }
  for (const auto& [landmark_id, keyframe_id] : result.outliers) map->EraseObservation(landmark_id, keyframe_id);
  for (const int id : moved) map->UpdateGeometry(id);
  return corrections;
}

}  // namespace mmvo
