#include "tracking/keyframe_tracking.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "mmvo/core/timing.h"
#include "mmvo/estimation/pnp_ransac.h"

namespace mmvo {

namespace {

// The point and line correspondences of the scored matches, with what CME's residuals need.
struct Correspondences {
  CmeInput cme;                 // points (keyframe frame), pixels, sigmas, depths; lines
  std::vector<int> point_sets;  // the point set of each point
};

Correspondences Assemble(const Keyframe& keyframe, const FrameFeatures& features, const RgbdFrame& frame,
                         const std::vector<ScoredMatch>& scored, const FrameMatches& matches, const TrackerOptions& o,
                         std::map<std::string, int>* useful) {
  Correspondences c;
  CmeInput& in = c.cme;
  for (const auto& sm : scored) {
    const Vec3& p = keyframe.points_kf[sm.set][sm.match.source];
    if (p.z() <= 0.0) continue;
    const cv::KeyPoint& kp = features.points[sm.set].keypoints[sm.match.target];
    c.point_sets.push_back(static_cast<int>(sm.set));
    in.points_source.push_back(p);
    in.pixels_target.emplace_back(kp.pt.x, kp.pt.y);
    in.point_sigma_px.push_back(PointSigmaPx(o.cme, o.features.orb.scale_factor, kp.octave));
    if (o.cme.depth_bf_px_m > 0.0) in.depth_target_m.push_back(ReliableDepthAt(frame, kp.pt, o.depth));
  }
  if (!o.cme.enabled) return c;
  for (size_t l = 0; l < matches.lines.size() && l < keyframe.lines_kf.size(); ++l) {
    for (const FeatureMatch& m : matches.lines[l]) {
      const Segment3& seg = keyframe.lines_kf[l][m.source];
      if (!seg.valid) continue;
      const auto& kl = features.lines[l].keylines[m.target];
      in.lines.push_back({seg.start, seg.end, Vec2(kl.startPointX, kl.startPointY), Vec2(kl.endPointX, kl.endPointY)});
      ++(*useful)[features.lines[l].detector];
    }
  }
  return c;
}

// PnP-RANSAC draws from the scorer's best share: scored matches come best first, and the ones
// dropped for lack of depth shift that prefix.
int SampleFirst(const Keyframe& keyframe, const std::vector<ScoredMatch>& scored, int sample_first) {
  int first = 0;
  for (int k = 0; k < sample_first && k < static_cast<int>(scored.size()); ++k) {
    if (keyframe.points_kf[scored[k].set][scored[k].match.source].z() > 0.0) ++first;
  }
  return first;
}

}  // namespace

KeyframeEstimate TrackAgainstKeyframe(const KeyframeTrackingInput& in, const TrackerOptions& options,
                                      const PinholeCamera& camera, MatchScorer* scorer, spdlog::logger* log) {
  const Keyframe& keyframe = *in.keyframe;
  const FrameFeatures& features = *in.features;
  KeyframeEstimate e;
  Stopwatch sw;
  FrameMatches matches;
  matches.points.resize(features.points.size());
  matches.lines.resize(features.lines.size());
  // Every set against its own matcher (Match is const): job j < point_sets is point set j, the
  // others line sets. Each job writes its own output, so the matches do not depend on the threads.
  const size_t point_sets = std::min(features.points.size(), keyframe.matchers.size());
  const size_t line_sets = std::min(features.lines.size(), keyframe.line_matchers.size());
  const auto match_set = [&](size_t j) {
    if (j < point_sets) {
      matches.points[j] = keyframe.matchers[j]->Match(features.points[j].descriptors);
    } else {
      const size_t l = j - point_sets;
      matches.lines[l] = keyframe.line_matchers[l]->Match(features.lines[l].descriptors);
    }
  };
  RunAll(in.run_jobs, point_sets + line_sets, match_set);
  e.num_matches = matches.NumPoints();
  e.num_line_matches = matches.NumLines();
  e.matching_ms = sw.ElapsedMs();

  sw.Restart();
  ScoringReport scoring;
  const std::vector<ScoredMatch> scored = scorer->Score(keyframe.features, features, matches, &scoring);
  e.scoring_ms = sw.ElapsedMs();

  sw.Restart();
  Correspondences c = Assemble(keyframe, features, *in.frame, scored, matches, options, &e.useful_by_detector);
  e.num_correspondences = static_cast<int>(c.cme.points_source.size());
  e.num_line_correspondences = static_cast<int>(c.cme.lines.size());
  for (size_t k = 0; k < features.points.size(); ++k) {
    e.keyframe_had.push_back(k < keyframe.features.points.size() && !keyframe.features.points[k].keypoints.empty());
  }
  for (size_t l = 0; l < features.lines.size(); ++l) {
    e.keyframe_had.push_back(l < keyframe.features.lines.size() && !keyframe.features.lines[l].keylines.empty());
  }
  const Isometry3& T_origin_kf = in.T_origin_kf;
  const Isometry3 T_cam_kf_prior = (T_origin_kf.inverse() * in.T_origin_pred).inverse();
  PnpRansacOptions pnp_options = options.pnp;
  if (scoring.sample_first > 0) pnp_options.sample_first = SampleFirst(keyframe, scored, scoring.sample_first);
  PnpReport pnp;
  bool ok = false;
  if (options.cme.enabled) {
    // Collaborated motion estimation: PnP-RANSAC, then the robust point(+line) refinement.
    if (in.keep_lines) e.lines = c.cme.lines;
    // On R_cam_kf: the prior on R_cam_origin composed with the keyframe's rotation.
    if (in.rotation_prior.enabled) c.cme.rotation_prior = in.rotation_prior.ComposedRight(T_origin_kf.linear());
    CmeReport cme;
    ok = EstimatePoseCme(options.cme, pnp_options, c.cme, camera, T_cam_kf_prior, &e.T_cam_kf, &cme, &pnp);
    if (c.cme.rotation_prior.enabled && log->should_log(spdlog::level::debug)) {
      log->debug("frame {}: IMU rotation prior sigma {:.3f} deg, estimate {:.3f} deg from it", in.frame->index,
                 RadToDeg(1.0) / c.cme.rotation_prior.sqrt_information(0, 0),
                 RadToDeg(LogSO3(e.T_cam_kf.linear() * c.cme.rotation_prior.R_target_source.transpose()).norm()));
    }
    e.inlier_rmse_px = cme.success ? cme.point_rmse_px : pnp.inlier_rmse_px;
    if (cme.success) e.covariance = cme.covariance;
    if (!cme.success && ok) log->debug("frame {}: CME kept the PnP pose: {}", in.frame->index, cme.failure);
  } else {
    ok = EstimatePosePnpRansac(pnp_options, c.cme.points_source, c.cme.pixels_target, camera, T_cam_kf_prior,
                               &e.T_cam_kf, &pnp);
    e.inlier_rmse_px = pnp.inlier_rmse_px;
  }
  e.motion_ms = sw.ElapsedMs();
  e.num_inliers = pnp.num_inliers;
  for (const auto& set : features.points) e.useful_by_detector[set.detector] = 0;
  for (int i : pnp.inliers) {
    if (i >= 0 && i < static_cast<int>(c.point_sets.size()))
      ++e.useful_by_detector[features.points[c.point_sets[i]].detector];
  }
  e.ok = ok;
  if (!ok) e.failure = pnp.failure;
  return e;
}

}  // namespace mmvo
