// LocalMap::AddKeyframe: association, creation, fusion of duplicates, culling, the keyframe bound.
#include <algorithm>
#include <cmath>

#include "mmvo/core/error.h"
#include "mmvo/estimation/observation.h"
#include "mmvo/map/local_map.h"

namespace mmvo {

namespace {

// Whether landmark position p_kf (keyframe frame) agrees with feature f of the keyframe within the
// chi² gates of bundle adjustment: reprojection, and depth where the keyframe has it.
bool Consistent(const MapKeyframe& kf, const FeatureRef& f, const Vec3& p_kf, const PinholeCamera& camera,
                const PyramidScale& pyramid, const MapBaOptions& ba) {
  Vec2 px;
  if (!camera.Project(p_kf, &px)) return false;
  const cv::KeyPoint& k = kf.features.points[f.set].keypoints[f.feature];
  const double sigma = OctaveSigmaPx(pyramid.scale_factor, k.octave);
  double e2 = ((px - Vec2(k.pt.x, k.pt.y)) / sigma).squaredNorm();
  const double z = kf.points_kf[f.set][f.feature].z();
  if (z <= 0.0) return e2 <= ba.chi2_reprojection;
  const double ed = DisparityResidual(ba.depth_bf_px_m, 1.0 / z, p_kf.z()) / sigma;
  e2 += ed * ed;
  return e2 <= ba.chi2_reprojection_depth;
}

}  // namespace

MapKeyframe* LocalMap::InsertKeyframe(int id, double timestamp_s, const Isometry3& T_origin_kf,
                                      const std::vector<PointFeatures>& points,
                                      const std::vector<std::vector<Vec3>>& points_kf) {
  MapKeyframe& kf = keyframes_[id];
  kf = MapKeyframe{};
  kf.id = id;
  kf.timestamp_s = timestamp_s;
  kf.T_origin_kf = T_origin_kf;
  kf.inserted = next_inserted_++;
  kf.features.points = points;  // lines are not mapped
  kf.points_kf = points_kf;
  kf.landmark_ids.resize(kf.features.points.size());
  kf.normalised.resize(kf.features.points.size());
  for (size_t s = 0; s < kf.features.points.size(); ++s) {
    const std::vector<cv::KeyPoint>& keypoints = kf.features.points[s].keypoints;
    kf.landmark_ids[s].assign(keypoints.size(), -1);
    // Undistorted once here rather than in every bundle adjustment that sees the keyframe.
    kf.normalised[s].reserve(keypoints.size());
    for (const cv::KeyPoint& k : keypoints) kf.normalised[s].push_back(camera_.Normalise(Vec2(k.pt.x, k.pt.y)));
  }
  grids_[id] = FeatureGrid(kf.features, camera_.width(), camera_.height());
  return &kf;
}

bool LocalMap::Mapped(const MapKeyframe& kf, size_t set) const {
  const auto& mapped = options_.detectors;
  return mapped.empty() || std::find(mapped.begin(), mapped.end(), kf.features.points[set].detector) != mapped.end();
}

int LocalMap::CreateUnmatched(MapKeyframe* kf) {
  int created = 0;
  for (size_t s = 0; s < kf->points_kf.size(); ++s) {
    if (!Mapped(*kf, s)) continue;
    for (size_t i = 0; i < kf->points_kf[s].size(); ++i) {
      if (kf->points_kf[s][i].z() <= 0.0 || kf->landmark_ids[s][i] >= 0) continue;
      CreateLandmark(kf, {static_cast<int>(s), static_cast<int>(i)});
      ++created;
    }
  }
  return created;
}

void LocalMap::FuseWithNeighbours(MapKeyframe* kf, int also, KeyframeInsertionReport* report) {
  std::vector<int> neighbours;
  for (const auto& [id, shared] : Covisibility(kf->id)) {
    if (static_cast<int>(neighbours.size()) >= options_.fuse_keyframes) break;
    neighbours.push_back(id);
  }
  if (also >= 0 && also != kf->id && std::find(neighbours.begin(), neighbours.end(), also) == neighbours.end()) {
    neighbours.push_back(also);
  }
  for (const int n : neighbours) {
    Fuse(LandmarksOf({kf->id}), &keyframes_.at(n), report);
  }
  std::vector<const Landmark*> theirs;
  for (const Landmark* lm : LandmarksOf(neighbours)) {
    if (!lm->ObservedBy(kf->id)) theirs.push_back(lm);
  }
  Fuse(theirs, kf, report);
}

KeyframeInsertionReport LocalMap::AddKeyframe(const NewKeyframe& nk) {
  ++revision_;
  KeyframeInsertionReport report;
  const int previous_id = keyframes_.empty() ? -1 : keyframes_.rbegin()->first;
  MapKeyframe& kf = *InsertKeyframe(nk.id, nk.timestamp_s, nk.T_origin_kf, nk.features->points, *nk.points_kf);
  kf.gyro_from = nk.gyro_from;
  kf.gyro = nk.gyro;

  // 1. The landmarks its frame was tracked with.
  std::vector<int> touched;
  for (const LandmarkMatch& m : nk.matches) {
    const auto it = landmarks_.find(m.landmark_id);  // it may have been culled or fused since
    if (it == landmarks_.end() || it->second.ObservedBy(kf.id) || kf.LandmarkAt(m.feature) >= 0) continue;
    AddObservation(&it->second, &kf, m.feature);
    touched.push_back(m.landmark_id);
    ++report.associated;
  }
  for (const int id : touched) {
    UpdateDescriptor(&landmarks_.at(id));
    UpdateGeometry(id);
  }
  // 2. New landmarks from the unmatched features with depth (of the mapped detectors).
  report.created += CreateUnmatched(&kf);
  // 3. Duplicates with the covisible keyframes (and the previous one, which tracking may have
  //    failed to connect): the new keyframe's landmarks into them, theirs into it.
  FuseWithNeighbours(&kf, previous_id, &report);

  // 4. Culling and the keyframe bound (the first inserted leaves first).
  for (auto& [id, lm] : landmarks_) {
    if (lm.created_keyframe != kf.id) ++lm.keyframes_since_creation;
  }
  report.culled = Cull();
  while (static_cast<int>(keyframes_.size()) > options_.max_keyframes) {
    RemoveOldestKeyframe();
    ++report.removed_keyframes;
  }
  return report;
}

AnchorInsertionReport LocalMap::AddAnchor(const AnchorKeyframe& a) {
  AnchorInsertionReport report;
  bool shaped = a.points_kf.size() == a.features.points.size();
  for (size_t s = 0; shaped && s < a.points_kf.size(); ++s) {
    shaped = a.points_kf[s].size() == a.features.points[s].keypoints.size() &&
             a.features.points[s].descriptors.rows == static_cast<int>(a.points_kf[s].size());
  }
  if (!shaped) {
    throw InvalidInput("LocalMap::AddAnchor: keyframe " + std::to_string(a.id) +
                       ": its point sets, 3D points and descriptors differ in count");
  }
  const auto target_it = keyframes_.find(a.keyframe_id);
  if (keyframes_.count(a.id) || target_it == keyframes_.end()) return report;
  ++revision_;
  report.added = true;
  MapKeyframe& kf = *InsertKeyframe(a.id, a.timestamp_s, a.T_origin_kf, a.features.points, a.points_kf);
  kf.anchor = true;
  MapKeyframe& target = target_it->second;
  // 1. The verified correspondences: the anchor's landmark, at its own position, takes over the
  //    newest keyframe's (and that one's other observers).
  const auto valid = [](const MapKeyframe& k, const FeatureRef& f) {
    return f.set >= 0 && f.set < static_cast<int>(k.landmark_ids.size()) && f.feature >= 0 &&
           f.feature < static_cast<int>(k.landmark_ids[f.set].size());
  };
  for (const auto& [fa, fk] : a.matches) {
    if (!valid(kf, fa) || !valid(target, fk) || fa.set != fk.set || !Mapped(kf, fa.set) || kf.LandmarkAt(fa) >= 0 ||
        kf.points_kf[fa.set][fa.feature].z() <= 0.0) {
      continue;
    }
    CreateLandmark(&kf, fa);
    const int mine = kf.LandmarkAt(fa);
    const int theirs = target.LandmarkAt(fk);
    if (theirs >= 0) {
      if (landmarks_.at(theirs).ObservedBy(kf.id)) continue;
      Merge(mine, theirs);
      ++report.merged;
    } else {
      Landmark& lm = landmarks_.at(mine);
      AddObservation(&lm, &target, fk);
      UpdateDescriptor(&lm);
      UpdateGeometry(mine);
      ++report.associated;
    }
  }
  // 2. The rest of its depth-valid features (of the mapped detectors).
  report.created += CreateUnmatched(&kf);
  // 3. Duplicates with its covisible keyframes (the newest one among them, by the merges).
  KeyframeInsertionReport fusion;
  FuseWithNeighbours(&kf, a.keyframe_id, &fusion);
  report.fused = fusion.fused + fusion.added_observations;
  while (static_cast<int>(keyframes_.size()) > options_.max_keyframes) RemoveOldestKeyframe();
  return report;
}

int LocalMap::Fuse(const std::vector<const Landmark*>& landmarks, MapKeyframe* target,
                   KeyframeInsertionReport* report) {
  ProjectionSearchInput in;
  in.features = &target->features;
  in.grid = &grids_.at(target->id);
  in.T_cam_origin = target->T_origin_kf.inverse();
  in.max_descriptor_distance = options_.search.fuse_max_descriptor_distance;
  const std::vector<LandmarkMatch> matches =
      SearchByProjection(landmarks, in, camera_, pyramid_, options_.search, nullptr);
  int fused = 0;
  for (const LandmarkMatch& m : matches) {
    const auto it = landmarks_.find(m.landmark_id);  // merged away earlier in this loop?
    if (it == landmarks_.end()) continue;
    Landmark& lm = it->second;
    const int other = target->LandmarkAt(m.feature);
    if (other == lm.id) continue;
    if (!Consistent(*target, m.feature, in.T_cam_origin * lm.p_origin, camera_, pyramid_, options_.ba)) continue;
    if (other >= 0) {
      // The landmark seen more often survives (ties: the older).
      const Landmark& o = landmarks_.at(other);
      const bool keep_this = lm.observations.size() > o.observations.size() ||
                             (lm.observations.size() == o.observations.size() && lm.id < o.id);
      if (keep_this) {
        Merge(lm.id, other);
      } else {
        Merge(other, lm.id);
      }
      ++fused;
    } else if (!lm.ObservedBy(target->id)) {
      AddObservation(&lm, target, m.feature);
      UpdateDescriptor(&lm);
      UpdateGeometry(lm.id);
      ++report->added_observations;
    }
  }
  report->fused += fused;
  return fused;
}

int LocalMap::Cull() {
  const MapCullingOptions& c = options_.culling;
  std::vector<int> bad;
  for (const auto& [id, lm] : landmarks_) {
    if (lm.FoundRatio() < c.min_found_ratio) {
      bad.push_back(id);
    } else if (lm.keyframes_since_creation == c.after_keyframes &&
               static_cast<int>(lm.observations.size()) < c.min_keyframes) {
      bad.push_back(id);
    }
  }
  for (const int id : bad) EraseLandmark(id);
  return static_cast<int>(bad.size());
}

}  // namespace mmvo
