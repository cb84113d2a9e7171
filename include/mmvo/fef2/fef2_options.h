// Options of FEF² — Feature Entity Fusion and Filtering (SPEC §5, thesis §4.4), with the
// thesis's numbers as defaults.
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

struct Fef2Options {
  // Intra-class collaboration (IACC): S_c = sum_d r~_d * w_d * n_d over a grid of cells.
  int grid_cols = 32;           // scoring grid columns
  int grid_rows = 24;           // scoring grid rows
  double weight_orb = 4.0;      // w_oFAST (detector "orb")
  double weight_censure = 2.0;  // w_CenSurE (detector "censure")
  double weight_gftt = 1.0;     // w_GFTT (detector "gftt")

  // GFTT size approximation from the oFAST sizes (thesis §4.4.1, side effect of IACC).
  // Fewer oFAST features than this in a cell (or pooled over its 8 neighbours) are too few.
  int size_min_orb = 1;
  // Size when neither this frame nor any previous one had oFAST features [px].
  double size_default_px = 31.0;
  // Off: GFTT keeps its fixed gftt.size_px (the MF configuration's behaviour).
  bool approximate_gftt_sizes = true;
  // GFTT features whose size is a fallback are "not suited for mapping": false keeps them out of
  // the keyframe's 3D points (they still match as the current frame's observations).
  bool map_fallback_sizes = false;

  // Inter-class collaboration (IRCC): point clusters around LSD baselines.
  bool use_line_clusters = true;         // IRCC on (needs a line detector)
  double baseline_drop_shortest = 0.25;  // share of the frame's shortest segments: no baselines
  double cluster_width_factor = 5.0;     // cluster rectangle width = factor x segment width
  double cluster_match_share = 0.5;      // correspond when more than this share of members match
  // S_IRCC of matches no cluster judges (outside every cluster; thesis leaves it open).
  double outside_cluster_score = 0.0;

  // Selection for motion estimation.
  std::string rank_by = "target";  // whose S_f ranks a match: target (current) | source (keyframe)
  double keep_share = 0.5;         // best share of matches by S_f handed to PnP
  int keep_min = 100;              // ... but at least this many where available
  // What the kept share is for: `subset` (the thesis) hands only the best-scored matches to motion
  // estimation; `sampling` hands all matches the scorer did not reject, best first, and PnP-RANSAC
  // draws its hypotheses from the kept best share only (consensus and refinement use all).
  std::string selection = "subset";

  void Visit(OptionVisitor& v);
  void Validate() const;
  // Validate, and the grid against the image it scores (no cell narrower than a pixel).
  void ValidateFor(int image_width_px, int image_height_px) const;
};

}  // namespace mmvo
