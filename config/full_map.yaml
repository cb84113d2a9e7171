# MMVO full + local map (SPEC §8, "local optimisation"), the default of the tools: `full`, then each
# frame is also tracked against a local map of landmarks, refined by sliding-window bundle
# adjustment on every new keyframe. Everything outside `map:` is `full`'s (see config/full.yaml),
# which stays the thesis system; docs/BENCHMARKS.md compares the two.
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
      # The best-scored half is PnP-RANSAC's sampling set and every surviving match takes part in
      # consensus and refinement; the thesis's `subset` (only the best half reaches PnP) is the
      # experiment `subset` in docs/BENCHMARKS.md.
      selection: sampling
      # GFTT keeps its fixed descriptor patch; the thesis's size approximation from the oFAST sizes
      # of its cell is the experiment `gftt_sizes`.
      approximate_gftt_sizes: false
  pnp:
    max_iterations: 300
    max_reprojection_px: 3.0
    min_inliers: 15
    refine_iterations: 1      # CME refines next (2 rounds and 30 LM iterations: experiment more_iterations)
  cme:
    enabled: true
    max_iterations: 10        # LM iterations per pass
    mode: joint               # lines take part in choosing the inliers and can carry a frame whose points
                              # fail PnP; the thesis's sequential arrangement: experiment `sequential`
    line_weight: 4.0          # a line block counts 4 point blocks (LSD lines are sub-pixel; weight 1:
                              # experiment line_weight_1)
    octave_sigmas: true       # point residuals in units of their pyramid level's pixel (experiment plain_pixels)
    depth_bf_px_m: 40.0       # the current frame's depth as a virtual disparity, ORB-SLAM2's TUM value
                              # (experiment no_depth_term)
  keyframe:
    selector: simple
    simple:
      min_inliers: 100
      min_inlier_ratio: 0.6   # against 0.5: experiment keyframe_ratio_0.5 (docs/BENCHMARKS.md)
  depth:
    min_depth_m: 0.3
    max_depth_m: 6.0
  # Rolling-shutter compensation with the motion prior, for cameras whose file gives readout_ms
  # (tum_fr1/fr2: 20 ms); without it: experiment global_shutter (docs/BENCHMARKS.md).
  rolling_shutter: true
  loss:
    max_predicted_s: 0.5
  # Beyond the thesis: a frame that cannot be tracked is located against every keyframe of the run
  # (place thumbnails, then PnP-RANSAC and a depth check) and continues its origin; a new origin
  # starts only after max_wait_s without success (thesis.yaml: at once).
  reloc:
    enabled: true
    max_wait_s: 5.0
  map:
    enabled: true
    # Memory bound: the oldest keyframe leaves first (with the landmarks only it saw). 60 hold one
    # loop of the synthetic hand-held room walk (~34 keyframes) and 12 s of fr1 (a keyframe per
    # ~6 frames), at ~0.3 MB a keyframe.
    max_keyframes: 60
    local_keyframes: 10       # the reference keyframe and its 9 most covisible ones
    # ... plus up to 5 keyframes at the same place that share no landmark yet: a camera coming
    # back finds what it mapped before (tests/map/long_sequence_test.cc: a 1500-frame walk that
    # passes its start again).
    nearby_keyframes: 5
    nearby_distance_m: 0.5
    nearby_angle_deg: 30.0
    # Duplicates of a new keyframe's landmarks are searched in its 2 most covisible keyframes and
    # the previous one: ~0.7 ms a keyframe each (6 and 10: experiments fuse_6, fuse_10).
    fuse_keyframes: 2
    min_matches: 30
    # Map reuse: at each new keyframe an older keyframe of the same place that has left the map
    # (found in the relocalisation database by its place thumbnail, verified by PnP-RANSAC and the
    # depth check, within 0.3 m / 10 deg of the keyframe's pose) comes back as a fixed BA anchor
    # (tracker.map.reuse in map_options.h; docs/benchmarks/relocalisation.md, "Map reuse").
    reuse:
      enabled: true
      min_similarity: 0.3
      max_candidates: 2
      min_inliers: 60
      max_correction_m: 0.3
      max_correction_deg: 10.0
      anchored_share: 0.8     # a keyframe tracked mostly against anchors already asks for none
    search:
      radius_px: 4.0          # ORB-SLAM2's, times 1.2^level, plus 3 sigma of the pose uncertainty
    ba:
      window_keyframes: 8
      thread: auto            # inline in sequential replay (deterministic), own thread when live or pipelined
      thread_nice: 10         # the own thread yields the CPU to extraction and tracking
      extraction_yield_ms: 20 # ... and waits while a frame is extracted (iteration boundaries, evaluations)
  # Time budget (tracker/budget.h): the frame period. Offline the controller uses its nominal stage
  # costs, which fit a 30 Hz (or slower) frame period, so replays are exactly those without a budget;
  # with --realtime or live input it measures, and under CPU contention it drops the detectors that
  # give least per ms and scales feature counts down before frames are dropped.
  budget_ms: -1
