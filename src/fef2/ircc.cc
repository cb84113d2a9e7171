#include "mmvo/fef2/ircc.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

float SegmentLength(const cv::line_descriptor::KeyLine& k) {
  return std::hypot(k.endPointX - k.startPointX, k.endPointY - k.startPointY);
}

// Points bucketed into square cells so that each cluster only tests the points near it
// (150 regions x 1500 points tested one by one would cost most of the FEF² budget).
class PointBuckets {
 public:
  explicit PointBuckets(const FrameFeatures& f) {
    float min_x = 0, min_y = 0, max_x = 0, max_y = 0;
    bool first = true;
    for (const auto& set : f.points) {
      for (const auto& k : set.keypoints) {
        if (first) {
          min_x = max_x = k.pt.x;
          min_y = max_y = k.pt.y;
          first = false;
        }
        min_x = std::min(min_x, k.pt.x);
        max_x = std::max(max_x, k.pt.x);
        min_y = std::min(min_y, k.pt.y);
        max_y = std::max(max_y, k.pt.y);
      }
    }
    x0_ = min_x;
    y0_ = min_y;
    // 16 px cells; coarser when stray coordinates spread the points far (bounded memory).
    cell_px_ = std::max({16.f, (max_x - min_x) / 1024.f, (max_y - min_y) / 1024.f});
    cols_ = static_cast<int>((max_x - min_x) / cell_px_) + 1;
    rows_ = static_cast<int>((max_y - min_y) / cell_px_) + 1;
    start_.assign(static_cast<size_t>(cols_) * rows_ + 1, 0);
    // Counting sort into one flat array (no per-cell vectors to allocate).
    for (const auto& set : f.points) {
      for (const auto& k : set.keypoints) ++start_[CellOf(k.pt) + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    refs_.resize(start_.back());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t s = 0; s < f.points.size(); ++s) {
      const auto& kps = f.points[s].keypoints;
      for (size_t i = 0; i < kps.size(); ++i) {
        refs_[fill[CellOf(kps[i].pt)]++] = PointRef{static_cast<int>(s), static_cast<int>(i)};
      }
    }
  }

  // Calls fn(ref) for every point whose cell meets the box [x_lo, x_hi] x [y_lo, y_hi].
  template <class Fn>
  void ForEachNear(float x_lo, float x_hi, float y_lo, float y_hi, Fn fn) const {
    if (refs_.empty()) return;
    const int c_lo = std::max(0, Clamp((x_lo - x0_) / cell_px_)),
              c_hi = std::min(cols_ - 1, Clamp((x_hi - x0_) / cell_px_));
    const int r_lo = std::max(0, Clamp((y_lo - y0_) / cell_px_)),
              r_hi = std::min(rows_ - 1, Clamp((y_hi - y0_) / cell_px_));
    for (int r = r_lo; r <= r_hi; ++r) {
      for (int c = c_lo; c <= c_hi; ++c) {
        const int cell = r * cols_ + c;
        for (int i = start_[cell]; i < start_[cell + 1]; ++i) fn(refs_[i]);
      }
    }
  }

 private:
  static int Clamp(float v) { return static_cast<int>(std::floor(std::clamp(v, -1.f, 1e6f))); }
  int CellOf(const cv::Point2f& p) const {
    const int c = std::min(cols_ - 1, static_cast<int>((p.x - x0_) / cell_px_));
    const int r = std::min(rows_ - 1, static_cast<int>((p.y - y0_) / cell_px_));
    return r * cols_ + c;
  }

  float x0_ = 0, y0_ = 0, cell_px_ = 16.f;
  int cols_ = 1, rows_ = 1;
  std::vector<int> start_;
  std::vector<PointRef> refs_;
};

}  // namespace

std::vector<std::pair<int, int>> SelectBaselines(const FrameFeatures& features, double drop_share) {
  std::vector<std::pair<int, int>> all;
  std::vector<float> length;
  for (size_t l = 0; l < features.lines.size(); ++l) {
    const auto& kls = features.lines[l].keylines;
    for (size_t i = 0; i < kls.size(); ++i) {
      all.emplace_back(static_cast<int>(l), static_cast<int>(i));
      length.push_back(SegmentLength(kls[i]));
    }
  }
  std::vector<int> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return length[a] < length[b]; });
  // floor: with N = 5 and 25 %, only the shortest one lies within the shortest 25 %.
  const size_t drop = static_cast<size_t>(std::floor(drop_share * static_cast<double>(all.size()) + 1e-9));
  std::vector<char> keep(all.size(), 1);
  for (size_t k = 0; k < drop; ++k) keep[order[k]] = 0;
  std::vector<std::pair<int, int>> out;
  for (size_t k = 0; k < all.size(); ++k) {
    if (keep[k]) out.push_back(all[k]);
  }
  return out;
}

bool InClusterRegion(const cv::Point2f& start, const cv::Point2f& end, float region_width_px, const cv::Point2f& p) {
  const double dx = end.x - start.x, dy = end.y - start.y;
  const double length = std::hypot(dx, dy);
  const double half_w = 0.5 * region_width_px;
  const double px = p.x - start.x, py = p.y - start.y;
  if (length <= 0.0) return std::abs(px) <= half_w && std::abs(py) <= half_w;
  const double ux = dx / length, uy = dy / length;
  const double along = px * ux + py * uy;    // from start towards end [px]
  const double across = -px * uy + py * ux;  // signed distance from the line [px]
  return along >= -half_w && along <= length + half_w && std::abs(across) <= half_w;
}

LineClusters BuildLineClusters(const FrameFeatures& features, const Fef2Options& options) {
  LineClusters out;
  out.of_point.resize(features.points.size());
  for (size_t s = 0; s < features.points.size(); ++s) out.of_point[s].resize(features.points[s].keypoints.size());
  out.of_line.resize(features.lines.size());
  for (size_t l = 0; l < features.lines.size(); ++l) {
    const auto& set = features.lines[l];
    if (set.widths_px.size() != set.keylines.size()) {
      throw InvalidInput("FEF² line clusters: line set '" + set.detector + "' has " +
                         std::to_string(set.widths_px.size()) + " widths_px for " +
                         std::to_string(set.keylines.size()) + " keylines");
    }
    out.of_line[l].assign(set.keylines.size(), -1);
  }
  const std::vector<std::pair<int, int>> baselines = SelectBaselines(features, options.baseline_drop_shortest);
  if (baselines.empty()) return out;

  const PointBuckets buckets(features);
  out.clusters.reserve(baselines.size());
  for (const auto& [l, i] : baselines) {
    const auto& kl = features.lines[l].keylines[i];
    LineCluster c;
    c.line_set = l;
    c.line_index = i;
    c.start = cv::Point2f(kl.startPointX, kl.startPointY);
    c.end = cv::Point2f(kl.endPointX, kl.endPointY);
    c.region_width_px = static_cast<float>(options.cluster_width_factor * features.lines[l].widths_px[i]);
    const int id = static_cast<int>(out.clusters.size());
    // The rectangle extends at most half the width (times sqrt 2 at the corners) beyond the
    // endpoints' bounding box; one pixel more absorbs rounding.
    const float m = 0.7072f * c.region_width_px + 1.f;
    buckets.ForEachNear(std::min(c.start.x, c.end.x) - m, std::max(c.start.x, c.end.x) + m,
                        std::min(c.start.y, c.end.y) - m, std::max(c.start.y, c.end.y) + m, [&](const PointRef& r) {
                          const cv::Point2f& p = features.points[r.set].keypoints[r.index].pt;
                          if (InClusterRegion(c.start, c.end, c.region_width_px, p)) c.members.push_back(r);
                        });
    // Bucket order is spatial; set/index order makes the member list independent of it.
    std::sort(c.members.begin(), c.members.end(),
              [](const PointRef& a, const PointRef& b) { return a.set != b.set ? a.set < b.set : a.index < b.index; });
    for (const PointRef& r : c.members) out.of_point[r.set][r.index].push_back(id);
    out.of_line[l][i] = id;
    out.clusters.push_back(std::move(c));
  }
  return out;
}

namespace {

// Targets of each source feature's matches, flattened: targets[first[i] .. first[i+1]).
struct MatchIndex {
  std::vector<int> first, targets;
};

MatchIndex IndexBySource(const std::vector<FeatureMatch>& matches, int num_source, int num_target,
                         const std::string& what) {
  MatchIndex idx;
  idx.first.assign(num_source + 1, 0);
  for (const auto& m : matches) {
    if (m.source < 0 || m.source >= num_source || m.target < 0 || m.target >= num_target) {
      throw InvalidInput("FEF²: " + what + " match " + std::to_string(m.source) + " -> " + std::to_string(m.target) +
                         " outside the features (" + std::to_string(num_source) + " source, " +
                         std::to_string(num_target) + " target)");
    }
    ++idx.first[m.source + 1];
  }
  std::partial_sum(idx.first.begin(), idx.first.end(), idx.first.begin());
  idx.targets.resize(matches.size());
  std::vector<int> fill(idx.first.begin(), idx.first.end() - 1);
  for (const auto& m : matches) idx.targets[fill[m.source]++] = m.target;
  return idx;
}

}  // namespace

std::vector<int> CorrespondClusters(const LineClusters& source, const LineClusters& target, const FrameMatches& matches,
                                    const Fef2Options& options) {
  std::vector<int> out(source.clusters.size(), -1);
  if (source.clusters.empty() || target.clusters.empty()) return out;

  std::vector<MatchIndex> points(source.of_point.size());
  for (size_t s = 0; s < source.of_point.size() && s < matches.points.size() && s < target.of_point.size(); ++s) {
    points[s] = IndexBySource(matches.points[s], static_cast<int>(source.of_point[s].size()),
                              static_cast<int>(target.of_point[s].size()), "point set " + std::to_string(s));
  }
  std::vector<MatchIndex> lines(source.of_line.size());
  for (size_t l = 0; l < source.of_line.size() && l < matches.lines.size() && l < target.of_line.size(); ++l) {
    lines[l] = IndexBySource(matches.lines[l], static_cast<int>(source.of_line[l].size()),
                             static_cast<int>(target.of_line[l].size()), "line set " + std::to_string(l));
  }

  std::vector<int> count(target.clusters.size(), 0);
  std::vector<int> stamp(target.clusters.size(),
                         -1);  // last member counted for each target cluster
  std::vector<int> touched;
  for (size_t c = 0; c < source.clusters.size(); ++c) {
    const LineCluster& sc = source.clusters[c];
    touched.clear();
    int member = 0;
    auto vote = [&](int t) {
      if (t < 0 || stamp[t] == member) return;
      if (count[t] == 0) touched.push_back(t);
      stamp[t] = member;
      ++count[t];
    };
    for (const PointRef& r : sc.members) {
      ++member;
      if (points[r.set].first.empty()) continue;  // no matches for this set
      const MatchIndex& idx = points[r.set];
      for (int k = idx.first[r.index]; k < idx.first[r.index + 1]; ++k) {
        for (int t : target.of_point[r.set][idx.targets[k]]) vote(t);
      }
    }
    ++member;
    if (!lines[sc.line_set].first.empty()) {
      const MatchIndex& idx = lines[sc.line_set];
      for (int k = idx.first[sc.line_index]; k < idx.first[sc.line_index + 1]; ++k) {
        vote(target.of_line[sc.line_set][idx.targets[k]]);
      }
    }
    const double needed = options.cluster_match_share * sc.NumMembers();
    int best = -1;
    for (int t : touched) {
      if (count[t] > needed && (best < 0 || count[t] > count[best] || (count[t] == count[best] && t < best))) best = t;
    }
    out[c] = best;
    for (int t : touched) {
      count[t] = 0;
      stamp[t] = -1;
    }
  }
  return out;
}

std::vector<std::vector<IrccVerdict>> JudgeMatches(const LineClusters& source, const LineClusters& target,
                                                   const std::vector<int>& correspondence,
                                                   const FrameMatches& matches) {
  std::vector<std::vector<IrccVerdict>> out(matches.points.size());
  for (size_t s = 0; s < matches.points.size(); ++s) {
    out[s].assign(matches.points[s].size(), IrccVerdict::kNoVerdict);
    if (s >= source.of_point.size() || s >= target.of_point.size()) continue;
    for (size_t k = 0; k < matches.points[s].size(); ++k) {
      const FeatureMatch& m = matches.points[s][k];
      if (m.source < 0 || m.source >= static_cast<int>(source.of_point[s].size()) || m.target < 0 ||
          m.target >= static_cast<int>(target.of_point[s].size())) {
        throw InvalidInput("FEF²: point set " + std::to_string(s) + " match " + std::to_string(m.source) + " -> " +
                           std::to_string(m.target) + " outside the features");
      }
      const std::vector<int>& target_clusters = target.of_point[s][m.target];
      bool judged = false, agrees = false;
      for (int c : source.of_point[s][m.source]) {
        const int t = correspondence[c];
        if (t < 0) continue;
        judged = true;
        if (std::find(target_clusters.begin(), target_clusters.end(), t) != target_clusters.end()) {
          agrees = true;
          break;
        }
      }
      if (judged) out[s][k] = agrees ? IrccVerdict::kAgree : IrccVerdict::kDisagree;
    }
  }
  return out;
}

double IrccScore(IrccVerdict verdict, double s_iacc, const Fef2Options& options) {
  switch (verdict) {
    case IrccVerdict::kAgree:
      return s_iacc;
    case IrccVerdict::kDisagree:
      return -s_iacc;
    case IrccVerdict::kNoVerdict:
      return options.outside_cluster_score;  // SPEC §5: thesis leaves it open
  }
  return options.outside_cluster_score;
}

}  // namespace mmvo
