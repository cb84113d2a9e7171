#include "mmvo/fef2/iacc.h"

#include <algorithm>
#include <cmath>

#include "mmvo/core/error.h"

namespace mmvo {

ScoringGrid::ScoringGrid(int width_px, int height_px, int cols, int rows)
    : cols_(cols), rows_(rows), col_per_px_(0.0), row_per_px_(0.0) {
  if (width_px <= 0 || height_px <= 0 || cols <= 0 || rows <= 0) {
    throw InvalidInput("ScoringGrid: image " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                       " and grid " + std::to_string(cols) + "x" + std::to_string(rows) + " must be positive");
  }
  col_per_px_ = static_cast<double>(cols) / width_px;
  row_per_px_ = static_cast<double>(rows) / height_px;
}

int ScoringGrid::Col(float x_px) const {
  const int c = static_cast<int>(std::floor(x_px * col_per_px_));
  return std::clamp(c, 0, cols_ - 1);
}

int ScoringGrid::Row(float y_px) const {
  const int r = static_cast<int>(std::floor(y_px * row_per_px_));
  return std::clamp(r, 0, rows_ - 1);
}

double DetectorWeight(const Fef2Options& options, const std::string& detector) {
  if (detector == "orb") return options.weight_orb;
  if (detector == "censure") return options.weight_censure;
  if (detector == "gftt") return options.weight_gftt;
  throw ConfigError("tracker.scoring.fef2: no IACC weight for point detector '" + detector +
                    "' (weights exist for orb, censure, gftt)");
}

std::vector<double> NormalisedResponses(const std::vector<cv::KeyPoint>& keypoints) {
  double max_abs = 0.0;
  for (const auto& k : keypoints) max_abs = std::max(max_abs, std::abs(static_cast<double>(k.response)));
  std::vector<double> out(keypoints.size(), 1.0);
  if (max_abs <= 0.0) return out;
  for (size_t i = 0; i < keypoints.size(); ++i) out[i] = std::abs(static_cast<double>(keypoints[i].response)) / max_abs;
  return out;
}

std::vector<double> ComputeCellScores(const FrameFeatures& features, const ScoringGrid& grid,
                                      const Fef2Options& options) {
  std::vector<double> scores(grid.NumCells(), 0.0);
  // Per set: the sum of r~ per cell. sum_i r~_i = mean(r~) * n, so S_c gets w_d * sum directly.
  std::vector<double> response_sum(grid.NumCells());
  std::vector<int> touched;
  for (const auto& set : features.points) {
    const double w = DetectorWeight(options, set.detector);
    const std::vector<double> r = NormalisedResponses(set.keypoints);
    touched.clear();
    for (size_t i = 0; i < set.keypoints.size(); ++i) {
      const int c = grid.Cell(set.keypoints[i].pt);
      if (response_sum[c] == 0.0) touched.push_back(c);
      response_sum[c] += r[i];
    }
    // A cell whose responses sum to 0 adds 0 anyway, so missing it in `touched` is harmless.
    for (int c : touched) {
      scores[c] += w * response_sum[c];
      response_sum[c] = 0.0;
    }
  }
  return scores;
}

std::vector<std::vector<double>> ComputeIaccScores(const FrameFeatures& features, int width_px, int height_px,
                                                   const Fef2Options& options) {
  const ScoringGrid grid(width_px, height_px, options.grid_cols, options.grid_rows);
  const std::vector<double> cells = ComputeCellScores(features, grid, options);
  std::vector<std::vector<double>> out(features.points.size());
  for (size_t s = 0; s < features.points.size(); ++s) {
    const auto& kps = features.points[s].keypoints;
    out[s].resize(kps.size());
    for (size_t i = 0; i < kps.size(); ++i) out[s][i] = cells[grid.Cell(kps[i].pt)];
  }
  return out;
}

GfttSizes ApproximateGfttSizes(const std::vector<cv::KeyPoint>& orb, const std::vector<cv::KeyPoint>& gftt,
                               int width_px, int height_px, const Fef2Options& options, const GfttSizePrior& previous) {
  const ScoringGrid grid(width_px, height_px, options.grid_cols, options.grid_rows);
  std::vector<double> size_sum(grid.NumCells(), 0.0);
  std::vector<int> count(grid.NumCells(), 0);
  double frame_sum = 0.0;
  for (const auto& k : orb) {
    const int c = grid.Cell(k.pt);
    size_sum[c] += k.size;
    ++count[c];
    frame_sum += k.size;
  }

  GfttSizes out;
  out.next = previous;
  if (!orb.empty()) out.next = GfttSizePrior{true, frame_sum / static_cast<double>(orb.size())};
  out.sizes_px.reserve(gftt.size());
  out.sources.reserve(gftt.size());
  out.not_for_mapping.reserve(gftt.size());
  for (const auto& k : gftt) {
    const int col = grid.Col(k.pt.x), row = grid.Row(k.pt.y);
    const int c = row * grid.cols() + col;
    double size = 0.0;
    SizeSource source = SizeSource::kCell;
    if (count[c] >= options.size_min_orb) {
      size = size_sum[c] / count[c];
    } else {
      // Pooled over the neighbours' features (not the mean of cell means): a neighbour with one
      // feature should not weigh as much as one with ten.
      double sum = 0.0;
      int n = 0;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r2 = row + dr, c2 = col + dc;
          if ((dr == 0 && dc == 0) || r2 < 0 || c2 < 0 || r2 >= grid.rows() || c2 >= grid.cols()) continue;
          sum += size_sum[r2 * grid.cols() + c2];
          n += count[r2 * grid.cols() + c2];
        }
      }
      if (n >= options.size_min_orb) {
        size = sum / n;
        source = SizeSource::kNeighbours;
      } else if (previous.valid) {
        size = previous.mean_size_px;
        source = SizeSource::kPreviousFrame;
      } else {
        size = options.size_default_px;
        source = SizeSource::kDefault;
      }
    }
    out.sizes_px.push_back(static_cast<float>(size));
    out.sources.push_back(source);
    out.not_for_mapping.push_back(source != SizeSource::kCell);
  }
  return out;
}

}  // namespace mmvo
