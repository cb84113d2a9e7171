# MMVO (MF): multi-feature baseline of the thesis (SPEC §9) — oFAST + GFTT + CenSurE points, each
# matched within its type, no FEF² and no collaborated motion estimation. LSD lines are extracted,
# described (LBD) and matched, and reported, ready for FEF² and the line refinement.
name: mf
description: ORB + GFTT + CenSurE points (and LSD/LBD lines reported), PnP-RANSAC, no FEF², no CME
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
    method: none
  pnp:
    max_iterations: 300
    max_reprojection_px: 3.0
    min_inliers: 15
  cme:
    enabled: false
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
