// The window problem taken from the map, and the result put back.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "mmvo/estimation/observation.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {

BaProblem BuildWindowProblem(const LocalMap& map, const PinholeCamera& camera) {
  BaProblem p;
  p.focal_px = 0.5 * (camera.options().fx + camera.options().fy);
  const auto& keyframes = map.keyframes();
  if (keyframes.empty()) return p;
  p.newest_keyframe = keyframes.rbegin()->first;
  // The map's keyframes as sorted arrays (a binary search per observation instead of map lookups),
  // with whether each is in the window and whether one of the problem's landmarks it observes.
  std::vector<int> ids;
  std::vector<const MapKeyframe*> kfs;
  ids.reserve(keyframes.size());
  kfs.reserve(keyframes.size());
  for (const auto& [id, kf] : keyframes) ids.push_back(id), kfs.push_back(&kf);
  const size_t n = ids.size();
  const size_t window_size = std::min(n, static_cast<size_t>(std::max(0, map.options().ba.window_keyframes)));
  std::vector<int> window(ids.end() - static_cast<long>(window_size), ids.end());
  std::vector<char> observed(n, 0);
  // 1 / sigma per pyramid octave, as OctaveSigmaPx gives it.
  std::vector<double> inv_sigma;
  const auto InvSigma = [&](int octave) {
    if (octave < 0) return 1.0 / OctaveSigmaPx(map.pyramid().scale_factor, octave);
    while (static_cast<int>(inv_sigma.size()) <= octave) {
      inv_sigma.push_back(1.0 / OctaveSigmaPx(map.pyramid().scale_factor, static_cast<int>(inv_sigma.size())));
    }
    return inv_sigma[static_cast<size_t>(octave)];
  };
  const std::vector<const Landmark*> landmarks = map.LandmarksOf(window);
  size_t expected = 0;
  for (const Landmark* lm : landmarks) expected += lm->observations.size() >= 2 ? lm->observations.size() : 0;
  p.observations.reserve(expected);
  for (const Landmark* lm : landmarks) {  // sorted by id
    if (lm->observations.size() < 2) continue;
    p.landmarks.emplace_hint(p.landmarks.end(), lm->id, lm->p_origin);
    for (const LandmarkObservation& o : lm->observations) {
      const size_t k = static_cast<size_t>(std::lower_bound(ids.begin(), ids.end(), o.keyframe_id) - ids.begin());
      if (k == n || ids[k] != o.keyframe_id) throw std::logic_error("BuildWindowProblem: an observer not in the map");
      const MapKeyframe& kf = *kfs[k];
      observed[k] = 1;
      const cv::KeyPoint& key = kf.features.points[o.feature.set].keypoints[o.feature.feature];
      BaObservation b;
      b.keyframe_id = o.keyframe_id;
      b.landmark_id = lm->id;
      b.normalised = kf.normalised[o.feature.set][o.feature.feature];
      b.inv_sigma = InvSigma(key.octave);
      b.depth_m = kf.points_kf[o.feature.set][o.feature.feature].z();
      p.observations.push_back(b);
    }
  }
  std::vector<int> fixed;
  for (size_t k = 0; k < n; ++k) {
    if (!observed[k]) continue;
    p.T_origin_kf.emplace_hint(p.T_origin_kf.end(), ids[k], kfs[k]->T_origin_kf);
    if (k + window_size < n) fixed.push_back(ids[k]);  // outside the window (the newest window_size)
  }
  for (const int id : window) {
    const MapKeyframe& kf = keyframes.at(id);
    if (kf.gyro_from < 0 || !p.T_origin_kf.count(id) || !p.T_origin_kf.count(kf.gyro_from)) continue;
    p.rotation_priors.push_back({kf.gyro_from, id, kf.gyro});
  }
  // The gauge: without an outside observer, the oldest window keyframe holds it.
  if (fixed.empty() && !p.T_origin_kf.empty()) fixed.push_back(p.T_origin_kf.begin()->first);
  p.fixed = fixed;  // sorted: ids are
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
