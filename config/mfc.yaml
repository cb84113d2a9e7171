# MMVO (MFC): MF + the FEF² scoring engine (SPEC §5, §9) — intra-class cell scores and LSD line
# clusters voting on matches (contradicting ones dropped); the best-scored half is PnP-RANSAC's
# sampling set; GFTT keeps its fixed patch (no size approximation). No CME, simple keyframe rule.
name: mfc
description: MF + FEF² (IACC cell scores, GFTT sizes, LSD line clusters), PnP-RANSAC, no CME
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
