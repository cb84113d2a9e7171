# MMVO (CME): MF + collaborated motion estimation (SPEC §6, §9) — PnP-RANSAC, then a robust
# Levenberg-Marquardt refinement over point reprojection and matched line segments.
name: cme
description: MF + collaborated motion estimation (points + LSD lines), no FEF²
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
    refine_iterations: 1      # CME refines next: one PnP refinement round is enough (measured, no accuracy loss)
  cme:
    enabled: true
    max_iterations: 10        # LM iterations per pass; measured no accuracy loss against 30 on fr1 xyz/rpy
    mode: joint               # lines take part in choosing the inliers (measured better than sequential)
    line_weight: 4.0          # a line block counts 4 point blocks: LSD lines are sub-pixel, points are not
    octave_sigmas: true       # point residuals in units of their pyramid level's pixel
    depth_bf_px_m: 40.0       # the current frame's depth as a virtual disparity (ORB-SLAM2's TUM value)
  keyframe:
    selector: simple
    simple:
      min_inliers: 100
      min_inlier_ratio: 0.6   # measured: 0.6 beats 0.5 for every configuration on both clips
  depth:
    min_depth_m: 0.3
    max_depth_m: 6.0
  loss:
    max_predicted_s: 0.5
