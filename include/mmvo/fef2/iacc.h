// FEF² intra-class collaboration (IACC, SPEC §5, thesis §4.4.1): cell scores from the agreement of
// several point detectors, and the GFTT size approximation from nearby oFAST features.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/features/types.h"
#include "mmvo/fef2/fef2_options.h"

namespace mmvo {

// The IACC grid over the image: `cols` x `rows` cells of equal size. Points outside the image
// (possible after sub-pixel refinement at the border) fall into the nearest border cell.
class ScoringGrid {
 public:
  ScoringGrid(int width_px, int height_px, int cols, int rows);
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int NumCells() const { return cols_ * rows_; }
  int Col(float x_px) const;
  int Row(float y_px) const;
  int Cell(const cv::Point2f& p) const { return Row(p.y) * cols_ + Col(p.x); }

 private:
  int cols_, rows_;
  double col_per_px_, row_per_px_;
};

// w_d of the detector with registry name `detector` ("orb", "censure", "gftt"). Any other name
// throws ConfigError naming tracker.scoring.fef2 and the detector: a detector without a weight
// would otherwise silently count for nothing.
double DetectorWeight(const Fef2Options& options, const std::string& detector);

// Responses normalised within one detector's collection: |r| / max |r| over the collection, in
// [0, 1]. Division by the maximum (not min–max) keeps the weakest feature's cell above zero, so
// the feature count n_d still counts there (the thesis: n is the primary measure, r~ refines it).
// The absolute value because CenSurE's response is signed (the blob's polarity). A collection
// whose responses are all 0 (a detector that does not rank) gets 1 for every feature.
std::vector<double> NormalisedResponses(const std::vector<cv::KeyPoint>& keypoints);

// S_c (Eq. 4.3) of every cell, row-major: S_c = sum_d r~_d * w_d * n_d, r~_d the mean normalised
// response of detector d's features in c. Point sets of the same detector are separate collections.
std::vector<double> ComputeCellScores(const FrameFeatures& features, const ScoringGrid& grid,
                                      const Fef2Options& options);

// S_f,IACC = S_c of the feature's cell, per point set, per keypoint.
std::vector<std::vector<double>> ComputeIaccScores(const FrameFeatures& features, int width_px, int height_px,
                                                   const Fef2Options& options);

// --- GFTT size approximation -------------------------------------------------------------------

// Where a GFTT size came from. Anything but kCell is a fallback: not suited for mapping.
enum class SizeSource { kCell, kNeighbours, kPreviousFrame, kDefault };

// Carried from frame to frame: the mean oFAST size of the last frame that had oFAST features.
struct GfttSizePrior {
  bool valid = false;
  double mean_size_px = 0.0;  // [px]
};

struct GfttSizes {
  std::vector<float> sizes_px;        // per GFTT keypoint [px]
  std::vector<SizeSource> sources;    // per GFTT keypoint
  std::vector<bool> not_for_mapping;  // per GFTT keypoint: size from a fallback
  GfttSizePrior next;                 // prior for the next frame (this frame's oFAST mean, or the old one)
};

// A GFTT feature's size = mean size of the oFAST features in its IACC cell; with fewer than
// options.size_min_orb there, the mean over the oFAST features pooled from the 8 neighbouring
// cells; with too few there as well, `previous`'s mean; without a valid prior,
// options.size_default_px. Cells: options' grid over a width_px x height_px image.
GfttSizes ApproximateGfttSizes(const std::vector<cv::KeyPoint>& orb, const std::vector<cv::KeyPoint>& gftt,
                               int width_px, int height_px, const Fef2Options& options, const GfttSizePrior& previous);

}  // namespace mmvo
