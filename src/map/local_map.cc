#include "mmvo/map/local_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core/hal/hal.hpp>

namespace mmvo {

LocalMap::LocalMap(const MapOptions& options, const PinholeCamera& camera, const PyramidScale& pyramid)
    : options_(options), camera_(camera), pyramid_(pyramid) {}

void LocalMap::Clear() {
  ++revision_;
  keyframes_.clear();
  grids_.clear();
  landmarks_.clear();
}

const Landmark* LocalMap::FindLandmark(int id) const {
  const auto it = landmarks_.find(id);
  return it == landmarks_.end() ? nullptr : &it->second;
}

const MapKeyframe* LocalMap::FindKeyframe(int id) const {
  const auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : &it->second;
}

void LocalMap::MarkVisible(const std::vector<int>& ids) {
  for (const int id : ids) {
    const auto it = landmarks_.find(id);
    if (it != landmarks_.end()) ++it->second.visible;
  }
}

void LocalMap::MarkFound(const std::vector<LandmarkMatch>& matches) {
  for (const LandmarkMatch& m : matches) {
    const auto it = landmarks_.find(m.landmark_id);
    if (it != landmarks_.end()) ++it->second.found;
  }
}

std::vector<std::pair<int, int>> LocalMap::Covisibility(int keyframe_id) const {
  const MapKeyframe* kf = FindKeyframe(keyframe_id);
  std::vector<std::pair<int, int>> out;
  if (kf == nullptr) return out;
  std::map<int, int> shared;
  for (const auto& set : kf->landmark_ids) {
    for (const int id : set) {
      if (id < 0) continue;
      for (const LandmarkObservation& o : landmarks_.at(id).observations) {
        if (o.keyframe_id != keyframe_id) ++shared[o.keyframe_id];
      }
    }
  }
  for (const auto& [id, n] : shared) {
    if (n >= options_.min_covisible_landmarks) out.emplace_back(id, n);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first > b.first;
  });
  return out;
}

std::vector<int> LocalMap::LocalKeyframes(int reference_id) const {
  std::vector<int> out;
  const MapKeyframe* ref = FindKeyframe(reference_id);
  if (ref == nullptr) return out;
  out.push_back(reference_id);
  for (const auto& [id, n] : Covisibility(reference_id)) {
    if (static_cast<int>(out.size()) >= options_.local_keyframes) break;
    out.push_back(id);
  }
  if (options_.nearby_keyframes == 0) return out;
  const Vec3 center = ref->T_origin_kf.translation();
  const Vec3 axis = ref->T_origin_kf.linear().col(2);
  const double min_cos = std::cos(DegToRad(options_.nearby_angle_deg));
  std::vector<std::pair<double, int>> nearby;
  for (const auto& [id, kf] : keyframes_) {
    if (std::find(out.begin(), out.end(), id) != out.end()) continue;
    const double d = (kf.T_origin_kf.translation() - center).norm();
    if (d <= options_.nearby_distance_m && kf.T_origin_kf.linear().col(2).dot(axis) >= min_cos)
      nearby.emplace_back(d, id);
  }
  std::sort(nearby.begin(), nearby.end());
  for (size_t i = 0; i < nearby.size() && static_cast<int>(i) < options_.nearby_keyframes; ++i) {
    out.push_back(nearby[i].second);
  }
  return out;
}

std::vector<const Landmark*> LocalMap::LandmarksOf(const std::vector<int>& keyframe_ids) const {
  std::vector<int> ids;
  for (const int k : keyframe_ids) {
    const MapKeyframe* kf = FindKeyframe(k);
    if (kf == nullptr) continue;
    for (const auto& set : kf->landmark_ids) {
      for (const int id : set) {
        if (id >= 0) ids.push_back(id);
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<const Landmark*> out;
  out.reserve(ids.size());
  for (const int id : ids) out.push_back(&landmarks_.at(id));
  return out;
}

LocalWindow LocalMap::Window(int reference_id) const {
  LocalWindow w;
  w.keyframes = LocalKeyframes(reference_id);
  w.landmarks = LandmarksOf(w.keyframes);
  return w;
}

void LocalMap::SetKeyframePose(int keyframe_id, const Isometry3& T_origin_kf) {
  ++revision_;
  const auto it = keyframes_.find(keyframe_id);
  if (it != keyframes_.end()) it->second.T_origin_kf = T_origin_kf;
}

void LocalMap::SetLandmarkPosition(int landmark_id, const Vec3& p_origin) {
  ++revision_;
  const auto it = landmarks_.find(landmark_id);
  if (it != landmarks_.end()) it->second.p_origin = p_origin;
}

void LocalMap::AddObservation(Landmark* lm, MapKeyframe* kf, const FeatureRef& f) {
  kf->landmark_ids[f.set][f.feature] = lm->id;
  const LandmarkObservation o{kf->id, f};
  const auto at = std::lower_bound(
      lm->observations.begin(), lm->observations.end(), o,
      [](const LandmarkObservation& a, const LandmarkObservation& b) { return a.keyframe_id < b.keyframe_id; });
  lm->observations.insert(at, o);
}

void LocalMap::EraseObservation(int landmark_id, int keyframe_id) {
  ++revision_;
  const auto it = landmarks_.find(landmark_id);
  if (it == landmarks_.end()) return;
  Landmark& lm = it->second;
  const auto o = std::find_if(lm.observations.begin(), lm.observations.end(),
                              [&](const LandmarkObservation& x) { return x.keyframe_id == keyframe_id; });
  if (o == lm.observations.end()) return;
  const auto kf = keyframes_.find(keyframe_id);
  if (kf != keyframes_.end() && kf->second.LandmarkAt(o->feature) == landmark_id) {
    kf->second.landmark_ids[o->feature.set][o->feature.feature] = -1;
  }
  // The descriptor is chosen among the newest descriptor_observations: an older observation's
  // going leaves it as it is.
  const bool in_descriptor_window =
      static_cast<size_t>(o - lm.observations.begin()) + DescriptorWindow(lm.observations.size()) >=
      lm.observations.size();
  lm.observations.erase(o);
  if (lm.observations.empty()) {
    landmarks_.erase(it);
    return;
  }
  if (in_descriptor_window) UpdateDescriptor(&lm);
  UpdateGeometry(landmark_id);
}

void LocalMap::EraseLandmark(int landmark_id) {
  const auto it = landmarks_.find(landmark_id);
  if (it == landmarks_.end()) return;
  for (const LandmarkObservation& o : it->second.observations) {
    const auto kf = keyframes_.find(o.keyframe_id);
    if (kf != keyframes_.end() && kf->second.LandmarkAt(o.feature) == landmark_id) {
      kf->second.landmark_ids[o.feature.set][o.feature.feature] = -1;
    }
  }
  landmarks_.erase(it);
}

void LocalMap::Merge(int keep_id, int drop_id) {
  Landmark& keep = landmarks_.at(keep_id);
  const Landmark drop = landmarks_.at(drop_id);
  landmarks_.erase(drop_id);
  for (const LandmarkObservation& o : drop.observations) {
    MapKeyframe& kf = keyframes_.at(o.keyframe_id);
    if (keep.ObservedBy(o.keyframe_id)) {
      // Both were seen by this keyframe (two features): the dropped one's feature is set free.
      if (kf.LandmarkAt(o.feature) == drop_id) kf.landmark_ids[o.feature.set][o.feature.feature] = -1;
    } else {
      AddObservation(&keep, &kf, o.feature);
    }
  }
  keep.visible += drop.visible;
  keep.found += drop.found;
  UpdateDescriptor(&keep);
  UpdateGeometry(keep_id);
}

size_t LocalMap::DescriptorWindow(size_t count) const {
  return options_.descriptor_observations > 0 ? std::min(count, static_cast<size_t>(options_.descriptor_observations))
                                              : count;
}

void LocalMap::UpdateDescriptor(Landmark* lm) {
  // ORB-SLAM2's distinctive descriptor: the observation with the least median distance to the
  // others (the first of equals), among the newest options_.descriptor_observations. Each distance
  // computed once, into a reused table.
  descriptor_rows_.clear();
  int cols = 0;
  const size_t count = lm->observations.size();
  const size_t limit = DescriptorWindow(count);
  for (size_t k = count > limit ? count - limit : 0; k < count; ++k) {
    const LandmarkObservation& o = lm->observations[k];
    const auto kf = keyframes_.find(o.keyframe_id);
    if (kf == keyframes_.end()) continue;
    const cv::Mat& d = kf->second.features.points[o.feature.set].descriptors;
    descriptor_rows_.push_back(d.ptr<uchar>(o.feature.feature));
    cols = d.cols;
  }
  const size_t n = descriptor_rows_.size();
  if (n == 0) return;
  descriptor_distances_.assign(n * n, 0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const int d = cv::hal::normHamming(descriptor_rows_[i], descriptor_rows_[j], cols);
      descriptor_distances_[i * n + j] = descriptor_distances_[j * n + i] = d;
    }
  }
  int best_median = -1;
  size_t best = 0;
  const auto mid = static_cast<long>((n - 1) / 2);
  for (size_t i = 0; i < n; ++i) {
    const auto row = descriptor_distances_.begin() + static_cast<long>(i * n);
    std::nth_element(row, row + mid, row + static_cast<long>(n));  // row i is not needed again
    const int median = row[mid];
    if (best_median < 0 || median < best_median) {
      best_median = median;
      best = i;
    }
  }
  lm->descriptor = cv::Mat(1, cols, CV_8U);  // a new buffer: copies of the landmark keep theirs
  std::memcpy(lm->descriptor.ptr<uchar>(0), descriptor_rows_[best], static_cast<size_t>(cols));
}

void LocalMap::UpdateGeometry(int landmark_id) {
  const auto it = landmarks_.find(landmark_id);
  if (it == landmarks_.end()) return;
  Landmark& lm = it->second;
  Vec3 normal = Vec3::Zero();
  const LandmarkObservation* ref = nullptr;
  for (const LandmarkObservation& o : lm.observations) {
    const auto kf = keyframes_.find(o.keyframe_id);
    if (kf == keyframes_.end()) continue;
    const Vec3 ray = lm.p_origin - kf->second.T_origin_kf.translation();
    if (ray.norm() > 0.0) normal += ray.normalized();
    if (ref == nullptr || o.keyframe_id == lm.created_keyframe) ref = &o;
  }
  if (ref == nullptr) return;
  if (normal.norm() > 0.0) lm.normal = normal.normalized();
  const MapKeyframe& kf = keyframes_.at(ref->keyframe_id);
  const double dist = (lm.p_origin - kf.T_origin_kf.translation()).norm();
  const int level = kf.features.points[ref->feature.set].keypoints[ref->feature.feature].octave;
  lm.max_distance_m = dist * std::pow(pyramid_.scale_factor, level);
  lm.min_distance_m = lm.max_distance_m / std::pow(pyramid_.scale_factor, pyramid_.levels - 1);
}

void LocalMap::CreateLandmark(MapKeyframe* kf, const FeatureRef& f) {
  Landmark lm;
  lm.id = next_landmark_id_++;
  lm.set = f.set;
  lm.p_origin = kf->T_origin_kf * kf->points_kf[f.set][f.feature];
  lm.descriptor = kf->features.points[f.set].descriptors.row(f.feature).clone();
  lm.created_keyframe = kf->id;
  Landmark& stored = landmarks_.emplace(lm.id, std::move(lm)).first->second;
  AddObservation(&stored, kf, f);
  UpdateGeometry(stored.id);
}

void LocalMap::RemoveOldestKeyframe() {
  const auto oldest = std::min_element(keyframes_.begin(), keyframes_.end(), [](const auto& a, const auto& b) {
    return a.second.inserted < b.second.inserted;
  });
  const int kf_id = oldest->first;
  std::vector<int> ids;
  for (const auto& set : oldest->second.landmark_ids) {
    for (const int id : set) {
      if (id >= 0) ids.push_back(id);
    }
  }
  for (const int id : ids) EraseObservation(id, kf_id);
  keyframes_.erase(kf_id);
  grids_.erase(kf_id);
}

}  // namespace mmvo
