// Homogeneous distribution of point features (SPEC §3, thesis §4.2.1): one selection applied by
// FeatureExtractor to every point detector's output, so that textured regions cannot take a
// detector's whole budget.
//
// The image is divided into `columns` x `rows` cells (64 x 48: 10 x 10 px at 640 x 480). Given a
// detector's candidates (it is asked for candidate_factor x its budget N; N counts as the number of
// candidates when there are fewer), each octave is selected on its own, with the share of N that
// its candidates have (largest remainder): a multi-scale
// detector keeps its own scale distribution, and features of different scales at one place do not
// compete (without this, the grid measured 217 instead of 290 correct ORB matches on the test pair,
// by trading coarse-level features for fine ones). Within one octave, with budget B:
//   1. per cell, candidates weaker than relative_threshold x the cell's best response are dropped
//      (the relative threshold of the thesis: a cell keeps only its competitive detections);
//   2. per cell, at most `cap` candidates survive, the strongest:
//        cap = max(1, ceil(cell_share * B / occupied_cells)), further bounded by max_per_cell if >
//        0,
//      occupied_cells being the cells with at least one candidate of the octave. With cell_share 1
//      the budget would be split evenly among the occupied cells; > 1 lets cells with several good
//      corners keep more while a dense region still cannot exceed its share;
//   3. the survivors are taken rank by rank: every cell's best, strongest first, then every
//      cell's second, ... until B are taken. A cell therefore gets its k-th feature only when
//      every occupied cell with k candidates left has had its (k-1)-th.
// Responses are compared only within one detector. The result is deterministic (ties keep the
// detector's order).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/options.h"

namespace mmvo {

// Section `features.grid`.
struct GridOptions {
  bool enabled = true;              // apply the selection to every point detector
  int columns = 64;                 // cells across the image
  int rows = 48;                    // cells down the image
  double relative_threshold = 0.2;  // keep a detection if response >= this x its cell's best, [0, 1]
  double cell_share = 2.0;          // cap per cell = max(1, ceil(cell_share * budget / occupied cells))
  int max_per_cell = 0;             // hard cap per cell on top of the share (0 = none)
  double candidate_factor = 3.0;    // detectors are asked for this x their budget (>= 1)

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (features.grid.<key>)
};

// What the selection did in one octave.
struct GridLevel {
  int octave = 0;
  int budget = 0;          // share of the detector's budget
  int occupied_cells = 0;  // cells with at least one candidate
  int cap = 0;             // per-cell cap applied
  int kept = 0;            // keypoints selected
};

struct GridSelection {
  std::vector<GridLevel> levels;  // octaves that had candidates, increasing
};

// Cell index (row-major) of level-0 point `pt` in an image of `size`; points outside are clamped to
// the border cells.
int GridCell(const cv::Point2f& pt, const cv::Size& size, const GridOptions& options);

// Replaces *keypoints by at most `budget` of them, chosen as described above: by octave, and in
// selection order within an octave.
GridSelection SelectOnGrid(const cv::Size& image_size, int budget, const GridOptions& options,
                           std::vector<cv::KeyPoint>* keypoints);

}  // namespace mmvo
