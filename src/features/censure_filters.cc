#include "features/censure_filters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace mmvo::internal {
namespace {

int BoxCount(int h) { return (2 * h + 1) * (2 * h + 1); }
int DiamondCount(int b) { return b < 0 ? 0 : 2 * b * b + 2 * b + 1; }

}  // namespace

std::vector<CensureScale> MakeCensureScales(int num_scales, bool star) {
  std::vector<CensureScale> scales;
  for (int n = 1; n <= num_scales; ++n) {
    CensureScale s;
    s.n = n;
    s.inner_box = n;
    s.outer_box = 2 * n;
    if (star) {
      s.inner_diamond = static_cast<int>(std::lround(n * std::sqrt(2.0)));
      s.outer_diamond = static_cast<int>(std::lround(2 * n * std::sqrt(2.0)));
    }
    const int inner = BoxCount(s.inner_box) + DiamondCount(s.inner_diamond);
    const int outer = BoxCount(s.outer_box) + DiamondCount(s.outer_diamond);
    s.inner_weight = 1.f / inner;
    s.ring_weight = 1.f / (outer - inner);
    s.margin = std::max(s.outer_box + 1, s.outer_diamond + 2);
    scales.push_back(s);
  }
  return scales;
}

void CensureIntegrals::Compute(const cv::Mat& gray, bool star) {
  cv::integral(gray, box, CV_32S);
  if (!star) return;
  const int rows = gray.rows, cols = gray.cols + 1;
  row_prefix_.create(rows, cols, CV_32S);
  cone_even.create(rows, cols, CV_32S);  // first the upper half-cones U, then Q_even
  cone_odd.create(rows, cols, CV_32S);   // first U again, then Q_odd
  lower_.create(rows, cols, CV_32S);     // lower half-cones L
  for (int y = 0; y < rows; ++y) {
    const uint8_t* in = gray.ptr<uint8_t>(y);
    int* r = row_prefix_.ptr<int>(y);
    r[0] = 0;
    for (int c = 1; c < cols; ++c) r[c] = r[c - 1] + in[c - 1];
  }
  // U(x, y) = rowsum(y, <= x) + U(x-1, y-1): top-down. L(x, y) = rowsum(y, <= x) + L(x-1, y+1).
  for (int y = 0; y < rows; ++y) {
    const int* r = row_prefix_.ptr<int>(y);
    int* u = cone_even.ptr<int>(y);
    u[0] = 0;
    if (y == 0) {
      for (int c = 1; c < cols; ++c) u[c] = r[c];
    } else {
      const int* up = cone_even.ptr<int>(y - 1);
      for (int c = 1; c < cols; ++c) u[c] = r[c] + up[c - 1];
    }
  }
  for (int y = rows - 1; y >= 0; --y) {
    const int* r = row_prefix_.ptr<int>(y);
    int* l = lower_.ptr<int>(y);
    l[0] = 0;
    if (y == rows - 1) {
      for (int c = 1; c < cols; ++c) l[c] = r[c];
    } else {
      const int* down = lower_.ptr<int>(y + 1);
      for (int c = 1; c < cols; ++c) l[c] = r[c] + down[c - 1];
    }
  }
  // Q_even = U + L - rowsum (row y counted twice); Q_odd(x, y) = U(x, y) + L(x, y + 1).
  for (int y = 0; y < rows; ++y) {
    const int* r = row_prefix_.ptr<int>(y);
    const int* l = lower_.ptr<int>(y);
    const int* l_next = y + 1 < rows ? lower_.ptr<int>(y + 1) : nullptr;
    int* even = cone_even.ptr<int>(y);
    int* odd = cone_odd.ptr<int>(y);
    for (int c = 0; c < cols; ++c) {
      const int u = even[c];
      even[c] = u + l[c] - r[c];
      odd[c] = u + (l_next ? l_next[c] : 0);
    }
  }
}

int CensureIntegrals::BoxSum(int x, int y, int h) const {
  const int* top = box.ptr<int>(y - h);
  const int* bottom = box.ptr<int>(y + h + 1);
  return bottom[x + h + 1] - bottom[x - h] - top[x + h + 1] + top[x - h];
}

int CensureIntegrals::DiamondSum(int x, int y, int b) const {
  const int* even = cone_even.ptr<int>(y);
  return even[x + b + 1] - cone_odd.ptr<int>(y - b - 1)[x] - cone_odd.ptr<int>(y + b)[x] + even[x - b];
}

namespace {

// Row pointers of one scale's lookups at one image row.
struct RowTaps {
  const int* box_in[2];   // integral rows y - hi and y + hi + 1
  const int* box_out[2];  // y - ho, y + ho + 1
  const int* even;        // cone_even row y
  const int* odd_in[2];   // cone_odd rows y - bi - 1 and y + bi
  const int* odd_out[2];  // y - bo - 1, y + bo
};

// AVX2 and baseline clones chosen at load time by an ifunc resolver. Not under ThreadSanitizer: the
// resolver runs during relocation, before TSan's runtime exists, and TSan instruments it (a crash
// at start-up); a TSan build has the baseline version only.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define MMVO_NO_TARGET_CLONES 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define MMVO_NO_TARGET_CLONES 1
#endif
#ifdef MMVO_NO_TARGET_CLONES
#define MMVO_AVX2_CLONES
#else
#define MMVO_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif

// One row of one scale, x in [x0, x1): plain loops over row pointers that the compiler vectorises,
// compiled for AVX2 and for the baseline and chosen at load time (the library targets baseline
// x86-64). Measured at 640 x 480, 7 star scales: 7.1 ms before vectorisation.
MMVO_AVX2_CLONES void BoxRow(const RowTaps& t, int hi, int ho, float wi, float wr, int x0, int x1,
                             float* __restrict out) {
  const int* __restrict a0 = t.box_in[0];
  const int* __restrict a1 = t.box_in[1];
  const int* __restrict b0 = t.box_out[0];
  const int* __restrict b1 = t.box_out[1];
  for (int x = x0; x < x1; ++x) {
    const int in = a1[x + hi + 1] - a1[x - hi] - a0[x + hi + 1] + a0[x - hi];
    const int all = b1[x + ho + 1] - b1[x - ho] - b0[x + ho + 1] + b0[x - ho];
    out[x] = static_cast<float>(in) * wi - static_cast<float>(all - in) * wr;
  }
}

MMVO_AVX2_CLONES void StarRow(const RowTaps& t, int hi, int ho, int bi, int bo, float wi, float wr, int x0, int x1,
                              float* __restrict out) {
  const int* __restrict a0 = t.box_in[0];
  const int* __restrict a1 = t.box_in[1];
  const int* __restrict b0 = t.box_out[0];
  const int* __restrict b1 = t.box_out[1];
  const int* __restrict e = t.even;
  const int* __restrict c0 = t.odd_in[0];
  const int* __restrict c1 = t.odd_in[1];
  const int* __restrict d0 = t.odd_out[0];
  const int* __restrict d1 = t.odd_out[1];
  for (int x = x0; x < x1; ++x) {
    const int in = a1[x + hi + 1] - a1[x - hi] - a0[x + hi + 1] + a0[x - hi] +  //
                   e[x + bi + 1] - c0[x] - c1[x] + e[x - bi];
    const int all = b1[x + ho + 1] - b1[x - ho] - b0[x + ho + 1] + b0[x - ho] +  //
                    e[x + bo + 1] - d0[x] - d1[x] + e[x - bo];
    out[x] = static_cast<float>(in) * wi - static_cast<float>(all - in) * wr;
  }
}

}  // namespace

namespace {

// Response row y of every scale into out[s] (W floats, columns [x0, x1) written).
void ResponseRows(const CensureIntegrals& ig, const std::vector<CensureScale>& scales, bool star, int y, int x0, int x1,
                  float* const* out) {
  for (size_t s = 0; s < scales.size(); ++s) {
    const CensureScale& sc = scales[s];
    const int hi = sc.inner_box, ho = sc.outer_box, bi = sc.inner_diamond, bo = sc.outer_diamond;
    RowTaps t{};
    t.box_in[0] = ig.box.ptr<int>(y - hi);
    t.box_in[1] = ig.box.ptr<int>(y + hi + 1);
    t.box_out[0] = ig.box.ptr<int>(y - ho);
    t.box_out[1] = ig.box.ptr<int>(y + ho + 1);
    if (star) {
      t.even = ig.cone_even.ptr<int>(y);
      t.odd_in[0] = ig.cone_odd.ptr<int>(y - bi - 1);
      t.odd_in[1] = ig.cone_odd.ptr<int>(y + bi);
      t.odd_out[0] = ig.cone_odd.ptr<int>(y - bo - 1);
      t.odd_out[1] = ig.cone_odd.ptr<int>(y + bo);
      StarRow(t, hi, ho, bi, bo, sc.inner_weight, sc.ring_weight, x0, x1, out[s]);
    } else {
      BoxRow(t, hi, ho, sc.inner_weight, sc.ring_weight, x0, x1, out[s]);
    }
  }
}

bool IsStar(const CensureIntegrals& ig, const std::vector<CensureScale>& scales) {
  return !ig.cone_even.empty() && scales.front().inner_diamond >= 0;
}

// 3 x 3 maximum and minimum of one scale around row `mid`, from its rows above/at/below, for
// x in [x0, x1). col_* are scratch of the row width.
MMVO_AVX2_CLONES void Extremes3x3(const float* __restrict up, const float* __restrict mid, const float* __restrict down,
                                  int x0, int x1, float* __restrict col_max, float* __restrict col_min,
                                  float* __restrict max3, float* __restrict min3) {
  for (int x = x0 - 1; x < x1 + 1; ++x) {
    col_max[x] = std::max(std::max(up[x], mid[x]), down[x]);
    col_min[x] = std::min(std::min(up[x], mid[x]), down[x]);
  }
  for (int x = x0; x < x1; ++x) {
    max3[x] = std::max(std::max(col_max[x - 1], col_max[x]), col_max[x + 1]);
    min3[x] = std::min(std::min(col_min[x - 1], col_min[x]), col_min[x + 1]);
  }
}

// flag[x] = 1 where v is >= its 3 x 3 neighbours at its scale (ties kept, resolved later), above
// the threshold and strictly above the 3 x 3 neighbourhoods of the scales below and above; the same
// mirrored for minima.
MMVO_AVX2_CLONES void FlagExtrema(const float* __restrict v, const float* __restrict max_here,
                                  const float* __restrict max_below, const float* __restrict max_above,
                                  const float* __restrict min_here, const float* __restrict min_below,
                                  const float* __restrict min_above, float threshold, int x0, int x1,
                                  uint8_t* __restrict flag) {
  for (int x = x0; x < x1; ++x) {
    const float r = v[x];
    // Bitwise, not short-circuit: branch-free so that it vectorises.
    const int is_max = (r >= threshold) & (r >= max_here[x]) & (r > max_below[x]) & (r > max_above[x]);
    const int is_min = (r <= -threshold) & (r <= min_here[x]) & (r < min_below[x]) & (r < min_above[x]);
    flag[x] = static_cast<uint8_t>(is_max | is_min);
  }
}

// Strict in-scale extremum (the flags allow ties).
bool StrictInScale(const float* up, const float* mid, const float* down, int x) {
  const float v = mid[x];
  const float n[8] = {up[x - 1], up[x], up[x + 1], mid[x - 1], mid[x + 1], down[x - 1], down[x], down[x + 1]};
  for (float w : n) {
    if (v > 0 ? w >= v : w <= v) return false;
  }
  return true;
}

}  // namespace

void ComputeCensureResponses(const CensureIntegrals& ig, const std::vector<CensureScale>& scales, int margin,
                             std::vector<cv::Mat>* responses) {
  const int rows = ig.box.rows - 1, cols = ig.box.cols - 1;
  responses->resize(scales.size());
  for (cv::Mat& r : *responses) r.create(rows, cols, CV_32F);
  const int x0 = margin, x1 = cols - margin;
  if (x1 <= x0 || rows - margin <= margin) return;
  const bool star = IsStar(ig, scales);
  cv::parallel_for_(cv::Range(margin, rows - margin), [&](const cv::Range& range) {
    std::vector<float*> out(scales.size());
    for (int y = range.start; y < range.end; ++y) {
      for (size_t s = 0; s < scales.size(); ++s) out[s] = (*responses)[s].ptr<float>(y);
      ResponseRows(ig, scales, star, y, x0, x1, out.data());
    }
  });
}

std::vector<CensureExtremum> FindCensureExtrema(const CensureIntegrals& ig, const std::vector<CensureScale>& scales,
                                                int margin, float threshold) {
  const int rows = ig.box.rows - 1, cols = ig.box.cols - 1;
  const int num_scales = static_cast<int>(scales.size());
  // Extrema need their 3 x 3 neighbourhood inside the responses, which start `margin` px in.
  const int y0 = margin + 1, y1 = rows - margin - 1, x0 = margin + 1, x1 = cols - margin - 1;
  std::vector<std::vector<CensureExtremum>> per_row(std::max(rows, 0));
  if (num_scales < 3 || y1 <= y0 || x1 <= x0) return {};
  const bool star = IsStar(ig, scales);
  // Rows are streamed: each stripe keeps the last three response rows of every scale (in cache) and
  // never writes a response image, which measured 3x faster than filtering whole images first. A
  // stripe recomputes two rows above it, so stripes are few and long (two per thread).
  const double stripes = std::max(1, 2 * cv::getNumThreads());
  cv::parallel_for_(
      cv::Range(y0, y1),
      [&](const cv::Range& range) {
        const size_t width = static_cast<size_t>(cols);
        std::vector<float> ring(static_cast<size_t>(num_scales) * 3 * width);
        std::vector<float> col_max(width), col_min(width), max3(num_scales * width), min3(num_scales * width);
        std::vector<uint8_t> flag(width);
        auto row_of = [&](int s, int y) { return ring.data() + (static_cast<size_t>(s) * 3 + (y % 3)) * width; };
        std::vector<float*> out(num_scales);
        auto compute = [&](int y) {
          for (int s = 0; s < num_scales; ++s) out[s] = row_of(s, y);
          ResponseRows(ig, scales, star, y, x0 - 1, x1 + 1, out.data());
        };
        compute(range.start - 1);
        compute(range.start);
        for (int y = range.start; y < range.end; ++y) {
          compute(y + 1);
          for (int s = 0; s < num_scales; ++s) {
            Extremes3x3(row_of(s, y - 1), row_of(s, y), row_of(s, y + 1), x0, x1, col_max.data(), col_min.data(),
                        max3.data() + s * width, min3.data() + s * width);
          }
          for (int s = 1; s + 1 < num_scales; ++s) {
            const float* v = row_of(s, y);
            FlagExtrema(v, max3.data() + s * width, max3.data() + (s - 1) * width, max3.data() + (s + 1) * width,
                        min3.data() + s * width, min3.data() + (s - 1) * width, min3.data() + (s + 1) * width,
                        threshold, x0, x1, flag.data());
            // Flags are sparse (a few %): skip eight at a time.
            for (int x = x0; x < x1;) {
              uint64_t word = 0;
              if (x + 8 <= x1) std::memcpy(&word, flag.data() + x, 8);
              if (x + 8 <= x1 && word == 0) {
                x += 8;
                continue;
              }
              const int end = std::min(x + 8, x1);
              for (; x < end; ++x) {
                if (flag[x] && v[x] != 0.f && StrictInScale(row_of(s, y - 1), v, row_of(s, y + 1), x)) {
                  per_row[y].push_back({x, y, s, v[x]});
                }
              }
            }
          }
        }
      },
      stripes);
  std::vector<CensureExtremum> all;
  for (const auto& row : per_row) all.insert(all.end(), row.begin(), row.end());
  return all;
}

}  // namespace mmvo::internal
