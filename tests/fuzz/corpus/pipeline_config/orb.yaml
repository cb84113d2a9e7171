# MMVO (ORB): the single-feature baseline of the thesis (SPEC §9) — oFAST + rBRIEF, keyframe ->
# frame matching with the ratio test, PnP-RANSAC with a constant-velocity prior, no FEF², no lines.
name: orb
description: ORB features only, PnP-RANSAC, simple keyframe rule
dataset:
  format: auto
  max_association_diff_s: 0.02
  on_corrupt_frame: skip
  unpaired_color: keep      # colour frames without depth are tracked, never keyframes
tracker:
  features:
    detectors: [orb]
    descriptor: rbrief
    orb:
      max_features: 500
  matcher:
    method: brute_force
    ratio: 0.8
  scoring:
    method: none
  pnp:
    max_iterations: 300
    max_reprojection_px: 3.0
    min_inliers: 15
  cme:
    enabled: false          # MMVO (ORB) has no collaborated motion estimation
  keyframe:
    selector: simple
    simple:
      min_inliers: 100
      min_inlier_ratio: 0.6   # against 0.5: experiment keyframe_ratio_0.5 (docs/BENCHMARKS.md)
  depth:
    min_depth_m: 0.3
    max_depth_m: 6.0
  loss:
    max_predicted_s: 0.5
