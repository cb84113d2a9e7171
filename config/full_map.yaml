# MMVO full + local map (SPEC §8, "local optimisation"): the full system (MFC + CME), then each
# frame is tracked against a local map of landmarks, refined by sliding-window bundle adjustment
# on every new keyframe. Measured on the fr1 xyz / rpy heads (TUM-script RPE 1 s): ATE 0.0103 /
# 0.0284 m against full's 0.0154 / 0.0303, RPE 0.0161 / 0.0347 against 0.0157 / 0.0334 m/s; on
# 1500 synthetic frames ATE 0.27x full's. Not the default: RPE is not better on either clip, and
# it costs ~25 ms a frame more on 2 cores (map tracking, keyframe insertion, bundle adjustment).
name: full_map
description: "full + local map: landmark tracking and sliding-window bundle adjustment"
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
      # Measured (docs/BENCHMARKS.md): handing PnP only the best half loses accuracy on every
      # sequence; the best half as RANSAC's sampling set keeps FEF²'s ranking where it helps.
      selection: sampling
      # The thesis's GFTT size approximation costs accuracy here (fr1/rpy 0.0486 against 0.0442 m/s
      # RPE with full): off, GFTT keeps its fixed size; selectable for the thesis's behaviour.
      approximate_gftt_sizes: false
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
  map:
    enabled: true
    # Memory bound: the oldest keyframe leaves first (with the landmarks only it saw). 60 hold one
    # loop of the synthetic hand-held room walk (~34 keyframes) and 12 s of fr1 (a keyframe per
    # ~6 frames), at ~0.3 MB a keyframe.
    max_keyframes: 60
    local_keyframes: 10       # the reference keyframe and its 9 most covisible ones
    # ... plus up to 5 keyframes at the same place that share no landmark yet: a camera coming
    # back finds what it mapped before. Measured on 1500 synthetic frames (2.7 loops): ATE 2.4 mm
    # against 3.7 mm without them (full: 8.8 mm); fr1 clips unchanged within their noise.
    nearby_keyframes: 5
    nearby_distance_m: 0.5
    nearby_angle_deg: 30.0
    min_matches: 30
    search:
      radius_px: 4.0          # ORB-SLAM2's, times 1.2^level, plus 3 sigma of the pose uncertainty
    ba:
      window_keyframes: 8
      thread: auto            # inline in sequential replay (deterministic), own thread when live or pipelined
