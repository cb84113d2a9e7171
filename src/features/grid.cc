#include "mmvo/features/grid.h"

#include <algorithm>
#include <cmath>

#include "mmvo/core/options.h"

namespace mmvo {

void GridOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "apply the homogeneous-distribution grid to every point detector");
  v.Field("columns", &columns, "grid cells across the image", Range::Closed(1, 1000));
  v.Field("rows", &rows, "grid cells down the image", Range::Closed(1, 1000));
  v.Field("relative_threshold", &relative_threshold, "keep responses >= this x the cell's best", Range::Fraction());
  v.Field("cell_share", &cell_share, "cap per cell = max(1, ceil(share x budget / occupied cells))", Range::Positive());
  v.Field("max_per_cell", &max_per_cell, "hard cap per cell (0 = none)", Range::NonNegative());
  v.Field("candidate_factor", &candidate_factor, "candidates asked of a detector per kept feature",
          Range::Closed(1.0, 100.0));
}

void GridOptions::Validate() const {
  GridOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.grid");
}

int GridCell(const cv::Point2f& pt, const cv::Size& size, const GridOptions& o) {
  const int cx = std::clamp(static_cast<int>(pt.x * o.columns / size.width), 0, o.columns - 1);
  const int cy = std::clamp(static_cast<int>(pt.y * o.rows / size.height), 0, o.rows - 1);
  return cy * o.columns + cx;
}

namespace {

// Steps 1-3 of grid.h on the candidates `idx` (one octave) with budget `budget`; appends the chosen
// indices to *chosen_out.
GridLevel SelectLevel(const std::vector<cv::KeyPoint>& kps, const std::vector<int>& idx, int budget,
                      const cv::Size& image_size, const GridOptions& o, std::vector<int>* chosen_out) {
  GridLevel level;
  level.budget = budget;
  const int n = static_cast<int>(idx.size());
  if (n == 0 || budget <= 0) return level;
  std::vector<int> cell(n), order(n);
  for (int i = 0; i < n; ++i) {
    cell[i] = GridCell(kps[idx[i]].pt, image_size, o);
    order[i] = i;
  }
  // By cell, strongest first within a cell; ties keep the detector's order (the index breaks them:
  // a stable sort's result, without its buffer).
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (cell[a] != cell[b]) return cell[a] < cell[b];
    if (kps[idx[a]].response != kps[idx[b]].response) return kps[idx[a]].response > kps[idx[b]].response;
    return a < b;
  });
  for (int i = 0; i < n; ++i) {
    if (i == 0 || cell[order[i]] != cell[order[i - 1]]) ++level.occupied_cells;
  }
  level.cap = std::max(1, static_cast<int>(std::ceil(o.cell_share * budget / level.occupied_cells)));
  if (o.max_per_cell > 0) level.cap = std::min(level.cap, o.max_per_cell);

  std::vector<int> rank(n, -1);  // rank within the cell of each survivor, -1 = dropped
  for (int i = 0, start = 0; i < n; ++i) {
    if (i > 0 && cell[order[i]] != cell[order[i - 1]]) start = i;
    const float best = kps[idx[order[start]]].response;
    // For a negative best (Harris on a weak corner) "this fraction of the best" is best / t.
    const float floor =
        best >= 0.f ? static_cast<float>(o.relative_threshold * best) : static_cast<float>(best / o.relative_threshold);
    const int r = i - start;
    if (r < level.cap && kps[idx[order[i]]].response >= floor) rank[order[i]] = r;
  }
  std::vector<int> chosen;
  for (int i = 0; i < n; ++i) {
    if (rank[i] >= 0) chosen.push_back(i);
  }
  std::sort(chosen.begin(), chosen.end(), [&](int a, int b) {
    if (rank[a] != rank[b]) return rank[a] < rank[b];
    if (kps[idx[a]].response != kps[idx[b]].response) return kps[idx[a]].response > kps[idx[b]].response;
    return a < b;
  });
  if (static_cast<int>(chosen.size()) > budget) chosen.resize(budget);
  for (int i : chosen) chosen_out->push_back(idx[i]);
  level.kept = static_cast<int>(chosen.size());
  return level;
}

}  // namespace

GridSelection SelectOnGrid(const cv::Size& image_size, int budget, const GridOptions& o,
                           std::vector<cv::KeyPoint>* keypoints) {
  GridSelection result;
  const std::vector<cv::KeyPoint>& kps = *keypoints;
  const int n = static_cast<int>(kps.size());
  if (n == 0 || budget <= 0) {
    keypoints->clear();
    return result;
  }
  int levels = 1;
  for (const cv::KeyPoint& k : kps) levels = std::max(levels, k.octave + 1);
  std::vector<std::vector<int>> by_octave(levels);
  for (int i = 0; i < n; ++i) by_octave[std::max(kps[i].octave, 0)].push_back(i);
  // Octave budgets proportional to the candidates (largest remainder, ties to the finer octave).
  const int total = std::min(budget, n);
  std::vector<int> share(levels);
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (int k = 0; k < levels; ++k) {
    const double exact = static_cast<double>(total) * by_octave[k].size() / n;
    share[k] = static_cast<int>(std::floor(exact));
    assigned += share[k];
    remainders.emplace_back(-(exact - share[k]), k);
  }
  std::sort(remainders.begin(), remainders.end());
  for (int i = 0; assigned < total; ++i, ++assigned) ++share[remainders[i].second];

  std::vector<int> chosen;
  chosen.reserve(total);
  for (int k = 0; k < levels; ++k) {
    if (by_octave[k].empty()) continue;
    GridLevel level = SelectLevel(kps, by_octave[k], share[k], image_size, o, &chosen);
    level.octave = k;
    result.levels.push_back(level);
  }
  std::vector<cv::KeyPoint> out;
  out.reserve(chosen.size());
  for (int i : chosen) out.push_back(kps[i]);
  *keypoints = std::move(out);
  return result;
}

}  // namespace mmvo
