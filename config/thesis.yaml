# MMVO as the thesis specifies it (SPEC §3-§7; thesis §4.2-§4.6, §5.3): the reference system for
# reproducing the thesis and a row of the ablation. Every setting that departs from the default
# configuration (`full`) is marked "departs:"; what each departure costs or buys is measured by
# ./scripts/experiments.sh (docs/EXPERIMENTS.md), not asserted here.
name: thesis
description: "the thesis's own system: FLANN-LSH / MIH matching, FEF² subset selection with GFTT sizes, sequential CME with the line-orientation term, two-stage keyframes"
dataset:
  format: auto
  max_association_diff_s: 0.02
  on_corrupt_frame: skip
  unpaired_color: keep      # colour frames without depth are tracked, never keyframes
tracker:
  features:
    detectors: [orb, gftt, censure]    # oFAST, GFTT, CenSurE (§4.2), 500 each (§5.3)
    descriptor: rbrief
    line_detectors: [lsd]
    line_descriptor: lbd
    orb:
      max_features: 500
    gftt:
      max_features: 500
    censure:
      max_features: 500
    lsd:
      variant: faithful     # departs: OpenCV's createLineSegmentDetector on the full image (full: our region-growing LSD)
      max_lines: 500        # departs: 500 per extractor as in §5.3 (full: the 150 longest)
    lbd:
      variant: opencv       # departs: line_descriptor::BinaryDescriptor (full: our band descriptor)
  matcher:
    method: flann_lsh       # departs: FLANN LSH k-NN + ratio test (§4.3; full: brute force)
    ratio: 0.8
  line_matcher:
    method: mih             # departs: multi-index hashing, BinaryDescriptorMatcher (§4.3; full: brute force)
    ratio: 0.8
  scoring:
    method: fef2
    fef2:
      use_line_clusters: true
      keep_share: 0.5
      keep_min: 100
      selection: subset               # departs: only the best 50 % (>= 100) reach PnP (full: they are its sampling set)
      approximate_gftt_sizes: true    # departs: GFTT size from the oFAST sizes of its cell (full: fixed patch)
      map_fallback_sizes: false       # fallback sizes are flagged as not suited for mapping
  pnp:
    max_iterations: 300
    max_reprojection_px: 3.0
    min_inliers: 15
  cme:
    enabled: true
    mode: sequential          # departs: PnP-RANSAC, then LM over its inliers and the lines (full: joint)
    line_residual: orientation  # departs: the thesis's line-orientation term (full: endpoint-to-line distances)
    line_weight: 1.0          # departs: a line block counts as much as a point block (full: 4)
    octave_sigmas: false      # departs: reprojection errors in plain pixels (full: per pyramid level)
    depth_bf_px_m: 0.0        # departs: no current-frame depth term (full: 40 px m)
  keyframe:
    selector: two_stage       # departs: the two-stage a-posteriori choice of §4.6 (full: simple)
    two_stage:
      collect_ratio: 0.5      # stage 1: inliers below 50 % of the keyframe's robust features ...
      collect_after_frames: 5 # ... for 5 successive frames
      min_inliers: 100        # stage 2: below the median keyframe correspondences or 100
      window_share: 0.25      # the best-rated of the last 25 % ...
      window_min: 3           # ... (at least 3) of the frames since the keyframe
  depth:
    min_depth_m: 0.3
    max_depth_m: 6.0
  loss:
    max_predicted_s: 0.5
  reloc:
    enabled: false            # the thesis: a loss of tracking starts a new origin (SPEC §6)
