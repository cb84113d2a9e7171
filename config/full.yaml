# MMVO (MFC+CME): the full system (SPEC §9) — multi-feature extraction, FEF² scoring with line
# clusters, PnP-RANSAC + collaborated motion estimation, two-stage keyframe selection.
name: full
description: "the full system (MFC + CME): MF + FEF² + collaborated motion estimation"
dataset:
  format: auto
  max_association_diff_s: 0.02
  on_corrupt_frame: skip
  unpaired_color: keep      # colour frames without depth are tracked, never keyframes
tracker:
  features:
    detectors: [orb, gftt, censure]
    descriptor: rbrief
    line_detectors: [lsd]
    line_descriptor: lbd
    orb:
      max_features: 500
  matcher:
    method: brute_force
    ratio: 0.8
  line_matcher:
    method: brute_force
    ratio: 0.8
  scoring:
    method: fef2
    fef2:
      use_line_clusters: true
      keep_share: 0.5
      keep_min: 100
  pnp:
    max_iterations: 300
    max_reprojection_px: 3.0
    min_inliers: 15
  cme:
    enabled: true
    mode: joint
  keyframe:
    selector: simple
    simple:
      min_inliers: 100
      min_inlier_ratio: 0.5
  depth:
    min_depth_m: 0.3
    max_depth_m: 6.0
  loss:
    max_predicted_s: 0.5
