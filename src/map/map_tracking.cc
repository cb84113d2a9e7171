#include "mmvo/map/map_tracking.h"

namespace mmvo {

bool TrackLocalMap(const LocalMap& map, const LocalWindow& window, const MapTrackingInput& in,
                   const PinholeCamera& camera, const CmeOptions& cme, MapTrackingReport* r) {
  *r = MapTrackingReport{};
  r->T_origin_cam = in.T_origin_cam;
  r->num_local_keyframes = static_cast<int>(window.keyframes.size());
  const std::vector<const Landmark*>& landmarks = window.landmarks;
  r->num_local_landmarks = static_cast<int>(landmarks.size());
  if (landmarks.empty()) {
    r->failure = "no local landmarks";
    return false;
  }
  const FeatureGrid grid(*in.features, camera.width(), camera.height());
  ProjectionSearchInput search;
  search.features = in.features;
  search.grid = &grid;
  search.T_cam_origin = in.T_origin_cam.inverse();
  search.covariance = &in.covariance;
  search.max_descriptor_distance = map.options().search.max_descriptor_distance;
  search.run_jobs = in.run_jobs;
  ProjectionSearchReport search_report;
  const std::vector<LandmarkMatch> matches =
      SearchByProjection(landmarks, search, camera, map.pyramid(), map.options().search, &search_report);
  r->in_view = std::move(search_report.in_view);
  r->num_candidates = static_cast<int>(matches.size());
  if (r->num_candidates < map.options().min_matches) {
    r->failure = "too few landmark matches: " + std::to_string(r->num_candidates);
    return false;
  }

  CmeInput input;
  input.lines = in.lines;
  input.rotation_prior = in.rotation_prior;
  for (const LandmarkMatch& m : matches) {
    const cv::KeyPoint& k = in.features->points[m.feature.set].keypoints[m.feature.feature];
    input.points_source.push_back(map.FindLandmark(m.landmark_id)->p_origin);
    input.pixels_target.emplace_back(k.pt.x, k.pt.y);
    input.point_sigma_px.push_back(PointSigmaPx(cme, map.pyramid().scale_factor, k.octave));
    if (cme.depth_bf_px_m > 0.0) input.depth_target_m.push_back((*in.points_cam)[m.feature.set][m.feature.feature].z());
  }
  Isometry3 T_cam_origin = search.T_cam_origin;
  if (!RefinePoseGated(cme, map.options().refine_gate_px, input, camera, &T_cam_origin, &r->refinement)) {
    r->failure = "refinement: " + r->refinement.failure;
    return false;
  }
  const std::vector<int>& inliers = r->refinement.inlier_points;
  if (static_cast<int>(inliers.size()) < map.options().min_matches) {
    r->failure = "too few landmark inliers: " + std::to_string(inliers.size());
    return false;
  }
  for (const int i : inliers) r->inliers.push_back(matches[i]);
  r->T_origin_cam = T_cam_origin.inverse();
  r->success = true;
  return true;
}

}  // namespace mmvo
