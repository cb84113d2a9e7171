#include "features/lsd_grow.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mmvo/core/pose.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mmvo::internal {
namespace {

// Pseudo-ordering of the seeds as in LSD, but with fixed bins of 1/4 grey level per px above the
// threshold (LSD scales 1024 bins to the image's largest gradient, which needs a second pass).
constexpr int kBins = 1024;

// log10 of the binomial tail P[X >= k], X ~ B(n, p): the probability that at least k of n
// independent pixels are aligned by chance. Summed from its first term; the terms fall off
// geometrically once k > n p, which is the only case where the result matters.
double Log10BinomialTail(int n, int k, double p) {
  if (k <= 0) return 0.0;
  if (k > n) return -1e9;
  const double log_first = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                           (n - k) * std::log1p(-p);
  double sum = 1.0, term = 1.0;
  const double odds = p / (1.0 - p);
  for (int i = k; i < n; ++i) {
    term *= (n - i) / (i + 1.0) * odds;
    sum += term;
    if (term < sum * 1e-12) break;
  }
  return std::min(0.0, (log_first + std::log(sum)) / std::log(10.0));
}

struct Rect {
  cv::Point2d centre, dir;  // dir: unit, along the segment
  double l_min = 0, l_max = 0, width = 1;
};

// LSD's rectangle of a region: through the gradient-weighted centroid, along the principal axis
// of the weighted pixel positions, just covering the pixels.
Rect RegionToRect(const std::vector<RegionPixel>& region, cv::Point2f mean_gradient) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const RegionPixel& p : region) {
    const double w = p.weight, x = p.x, y = p.y;
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
    syy += w * y * y;
  }
  Rect r;
  r.centre = {sx / sw, sy / sw};
  const double cxx = sxx / sw - r.centre.x * r.centre.x, cxy = sxy / sw - r.centre.x * r.centre.y,
               cyy = syy / sw - r.centre.y * r.centre.y;
  const double theta = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  r.dir = {std::cos(theta), std::sin(theta)};
  // Orientation: the gradient must point along (dy, -dx) of the direction (line_geometry.h).
  if (r.dir.x * -mean_gradient.y + r.dir.y * mean_gradient.x < 0) r.dir = -r.dir;
  double w_min = 0, w_max = 0;
  for (const RegionPixel& p : region) {
    const double dx = p.x - r.centre.x, dy = p.y - r.centre.y;
    const double l = dx * r.dir.x + dy * r.dir.y, w = -dx * r.dir.y + dy * r.dir.x;
    r.l_min = std::min(r.l_min, l);
    r.l_max = std::max(r.l_max, l);
    w_min = std::min(w_min, w);
    w_max = std::max(w_max, w);
  }
  r.width = std::max(1.0, w_max - w_min);
  return r;
}

// One row of the gradient on LSD's 2x2 stencil (rows a = y and c = y + 1), located at the
// stencil's centre (x + 0.5, y + 0.5), for x in [1, cols - 2]: unit direction (zero below the
// threshold) and 1 + magnitude class (0 below the threshold). The class doubles as the
// magnitude (to 1/4 grey level, which is all the rectangle weights need): no magnitude image, so
// the growing loop touches 6 bytes per pixel instead of 10.
void GradientRow(const uint8_t* a, const uint8_t* c, int cols, float threshold, int16_t* dir, uint16_t* bin) {
  const float threshold2 = 4.f * threshold * threshold;  // on the doubled components below
  int x = 1;
#if defined(__SSE2__)
  // Eight pixels per step; std::sqrt would keep the compiler from vectorising (errno).
  const __m128i zero = _mm_setzero_si128();
  const __m128 th2 = _mm_set1_ps(threshold2), unit = _mm_set1_ps(kUnitScale), half = _mm_set1_ps(0.5f),
               th = _mm_set1_ps(threshold), per_unit = _mm_set1_ps(kBinsPerUnit), top = _mm_set1_ps(kBins - 2.f),
               tiny = _mm_set1_ps(1e-6f);
  const __m128i one = _mm_set1_epi32(1);
  const auto load = [&](const uint8_t* p) {
    return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
  };
  for (; x + 8 <= cols - 1; x += 8) {
    const __m128i A = load(a + x), B = load(a + x + 1), C = load(c + x), D = load(c + x + 1);
    const __m128i gx = _mm_sub_epi16(_mm_add_epi16(B, D), _mm_add_epi16(A, C));
    const __m128i gy = _mm_sub_epi16(_mm_add_epi16(C, D), _mm_add_epi16(A, B));
    const __m128i pairs[2] = {_mm_unpacklo_epi16(gx, gy), _mm_unpackhi_epi16(gx, gy)};
    __m128i classes[2];
    for (int h = 0; h < 2; ++h) {
      const __m128 m2 = _mm_cvtepi32_ps(_mm_madd_epi16(pairs[h], pairs[h]));
      const __m128 norm2 = _mm_sqrt_ps(m2);
      const __m128 usable = _mm_cmpgt_ps(m2, th2);
      const __m128 inv = _mm_and_ps(usable, _mm_div_ps(unit, _mm_max_ps(norm2, tiny)));
      // Sign-extend the interleaved (gx, gy) pairs to int32 and scale each pair by its pixel's 1/|g|.
      const __m128i lo = _mm_srai_epi32(_mm_unpacklo_epi16(pairs[h], pairs[h]), 16);
      const __m128i hi = _mm_srai_epi32(_mm_unpackhi_epi16(pairs[h], pairs[h]), 16);
      const __m128i ulo = _mm_cvttps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(lo), _mm_unpacklo_ps(inv, inv)));
      const __m128i uhi = _mm_cvttps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(hi), _mm_unpackhi_ps(inv, inv)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dir + 2 * x + 8 * h), _mm_packs_epi32(ulo, uhi));
      const __m128 m = _mm_mul_ps(half, norm2);
      const __m128 cls = _mm_min_ps(top, _mm_max_ps(_mm_setzero_ps(), _mm_mul_ps(_mm_sub_ps(m, th), per_unit)));
      classes[h] = _mm_and_si128(_mm_castps_si128(usable), _mm_add_epi32(_mm_cvttps_epi32(cls), one));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(bin + x), _mm_packs_epi32(classes[0], classes[1]));
  }
#endif
  for (; x + 1 < cols; ++x) {
    const int gx2 = a[x + 1] + c[x + 1] - a[x] - c[x];
    const int gy2 = c[x] + c[x + 1] - a[x] - a[x + 1];
    const float m2 = static_cast<float>(gx2 * gx2 + gy2 * gy2);
    const float norm2 = std::sqrt(m2);
    const bool usable = m2 > threshold2;
    const float inv = usable ? kUnitScale / norm2 : 0.f;
    dir[2 * x] = static_cast<int16_t>(gx2 * inv);
    dir[2 * x + 1] = static_cast<int16_t>(gy2 * inv);
    const float cls = std::clamp((0.5f * norm2 - threshold) * kBinsPerUnit, 0.f, kBins - 2.f);
    bin[x] = usable ? static_cast<uint16_t>(1 + static_cast<int>(cls)) : 0;
  }
}

// The outer ring of pixels stays unusable: the growing loop reads all 8 neighbours without bounds
// checks. `direction` has a few spare entries at the end for the vector loads of GrowRegion.
void ComputeGradient(const cv::Mat& gray, float threshold, GrowScratch* s) {
  const int rows = gray.rows, cols = gray.cols;
  const size_t total = static_cast<size_t>(rows) * cols;
  s->direction.assign(2 * total + 16, 0);
  s->bin.assign(total, 0);
  for (int y = 1; y + 1 < rows; ++y) {
    const size_t row = static_cast<size_t>(y) * cols;
    GradientRow(gray.ptr<uint8_t>(y), gray.ptr<uint8_t>(y + 1), cols, threshold, s->direction.data() + 2 * row,
                s->bin.data() + row);
  }
}

bool Usable(const GrowScratch& s, int i) { return s.direction[2 * i] != 0 || s.direction[2 * i + 1] != 0; }

// Usable pixels by decreasing magnitude class (a counting sort).
void OrderPixels(GrowScratch* s) {
  const int total = static_cast<int>(s->bin.size());
  const uint16_t* bin = s->bin.data();
  s->histogram.assign(kBins + 1, 0);
  int usable = 0;
  for (int i = 0; i < total; ++i) {
    // Skipping the unusable pixels also avoids a chain of increments of one counter.
    if (bin[i] == 0) continue;
    ++s->histogram[kBins - bin[i]];
    ++usable;
  }
  for (int b = 1; b <= kBins; ++b) s->histogram[b] += s->histogram[b - 1];
  s->order.resize(usable);
  for (int i = 0; i < total; ++i) {
    if (bin[i] != 0) s->order[s->histogram[kBins - 1 - bin[i]]++] = i;
  }
}

struct Neighbourhood {
  int offset[8];
  int16_t dx[8], dy[8];
  explicit Neighbourhood(int cols) {
    int j = 0;
    for (int16_t y = -1; y <= 1; ++y) {
      for (int16_t x = -1; x <= 1; ++x) {
        if (x == 0 && y == 0) continue;
        offset[j] = y * cols + x;
        dx[j] = x;
        dy[j] = y;
        ++j;
      }
    }
  }
};

// Bit j set when neighbour j of pixel `index` (Neighbourhood order) has a gradient within the
// tolerance of the unit direction r: ux * rx + uy * ry > cos_tau, in fixed point. Used and
// unusable pixels hold the zero vector and never pass.
inline unsigned AlignedNeighbours(const int16_t* dir, int index, int cols, float rx, float ry,
                                  [[maybe_unused]] const Neighbourhood& nb, int limit) {
  const int rxi = static_cast<int>(rx * kUnitScale), ryi = static_cast<int>(ry * kUnitScale);
#if defined(__SSE2__)
  // Each load covers the pixels x - 1 .. x + 2 of a row as (ux, uy) int16 pairs; madd gives
  // their dot products with (rx, ry) as int32.
  const __m128i r =
      _mm_set1_epi32(static_cast<int>((static_cast<uint32_t>(ryi) << 16) | (static_cast<uint32_t>(rxi) & 0xffffu)));
  const __m128i lim = _mm_set1_epi32(limit);
  const auto row_mask = [&](int first) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(dir + 2 * first));
    return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(_mm_madd_epi16(v, r), lim))));
  };
  const unsigned up = row_mask(index - cols - 1), mid = row_mask(index - 1), down = row_mask(index + cols - 1);
  return (up & 7u) | ((mid & 1u) << 3) | (((mid >> 2) & 1u) << 4) | ((down & 7u) << 5);
#else
  unsigned mask = 0;
  for (int j = 0; j < 8; ++j) {
    const int n = index + nb.offset[j];
    if (dir[2 * n] * rxi + dir[2 * n + 1] * ryi > limit) mask |= 1u << j;
  }
  return mask;
#endif
}

inline float InverseNorm(float x, float y) {
#if defined(__SSE2__)
  // 12-bit reciprocal square root: the direction only enters alignment tests of 22.5 deg
  // tolerance, and the full-precision sqrt + division sat on the critical path of the loop below.
  return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x * x + y * y)));
#else
  return 1.f / std::sqrt(x * x + y * y);
#endif
}

// Grows the region of `seed` over free pixels whose gradient direction is within the tolerance of
// the region's mean direction; returns that mean direction. As in LSD the direction follows the
// region as it grows, here updated once per examined pixel (after its 8 neighbours were tested
// against the previous direction) rather than after every joining pixel.
cv::Point2f GrowRegion(int seed, int cols, float cos_tau, const Neighbourhood& nb, GrowScratch* s) {
  int16_t* dir = s->direction.data();
  const uint16_t* bin = s->bin.data();
  // Magnitude at the centre of a pixel's class.
  const auto weight = [&](int i) { return s->magnitude_base + bin[i] * (1.f / kBinsPerUnit); };
  std::vector<RegionPixel>& region = s->region;
  region.clear();
  region.push_back({seed, static_cast<int16_t>(seed % cols), static_cast<int16_t>(seed / cols), dir[2 * seed],
                    dir[2 * seed + 1], weight(seed)});
  dir[2 * seed] = dir[2 * seed + 1] = 0;
  float sum_x = region[0].ux, sum_y = region[0].uy;
  float rx = sum_x / kUnitScale, ry = sum_y / kUnitScale;
  const int limit = static_cast<int>(cos_tau * kUnitScale * kUnitScale);
  for (size_t i = 0; i < region.size(); ++i) {
    const RegionPixel p = region[i];
    unsigned mask = AlignedNeighbours(dir, p.index, cols, rx, ry, nb, limit);
    if (mask == 0) continue;
    do {
      const int j = __builtin_ctz(mask);
      mask &= mask - 1;
      const int n = p.index + nb.offset[j];
      const int16_t ux = dir[2 * n], uy = dir[2 * n + 1];
      dir[2 * n] = dir[2 * n + 1] = 0;
      region.push_back(
          {n, static_cast<int16_t>(p.x + nb.dx[j]), static_cast<int16_t>(p.y + nb.dy[j]), ux, uy, weight(n)});
      sum_x += ux;
      sum_y += uy;
    } while (mask != 0);
    const float inv = InverseNorm(sum_x, sum_y);
    rx = sum_x * inv;
    ry = sum_y * inv;
  }
  return {rx, ry};
}

bool Dense(const Rect& r, size_t k, double threshold) {
  return static_cast<double>(k) >= threshold * std::max(1e-9, r.l_max - r.l_min) * r.width;
}

void Release(const RegionPixel& p, GrowScratch* s) {
  s->direction[2 * p.index] = p.ux;
  s->direction[2 * p.index + 1] = p.uy;
}

cv::Point2f MeanDirection(const std::vector<RegionPixel>& region) {
  float sx = 0, sy = 0;
  for (const RegionPixel& p : region) {
    sx += p.ux;
    sy += p.uy;
  }
  const float norm = std::sqrt(sx * sx + sy * sy);
  return norm > 0 ? cv::Point2f(sx / norm, sy / norm) : cv::Point2f(0, 0);
}

// LSD's answer to regions too sparse for their rectangle (curves, junctions, noise pixels that
// happened to align): regrow from the seed with a tolerance fitted to the directions near the
// seed, then shrink the region around the seed until it is dense enough. Pixels leaving the
// region become free seeds again. Returns false if nothing dense is left.
bool Densify(int cols, float cos_tau_max, const Neighbourhood& nb, const GrowParams& params, GrowScratch* s,
             cv::Point2f* direction, Rect* rect) {
  std::vector<RegionPixel>& region = s->region;
  const RegionPixel seed = region[0];
  const auto seed_dist2 = [&](const RegionPixel& p) {
    const float dx = static_cast<float>(p.x - seed.x), dy = static_cast<float>(p.y - seed.y);
    return dx * dx + dy * dy;
  };
  // Spread of the directions within one rectangle width of the seed, relative to the seed's.
  double sum = 0, sum2 = 0;
  int n = 0;
  const float width2 = static_cast<float>(rect->width * rect->width);
  for (const RegionPixel& p : region) {
    Release(p, s);
    if (seed_dist2(p) >= width2) continue;
    const double a = std::atan2(static_cast<double>(p.uy) * seed.ux - static_cast<double>(p.ux) * seed.uy,
                                static_cast<double>(p.ux) * seed.ux + static_cast<double>(p.uy) * seed.uy);
    sum += a;
    sum2 += a * a;
    ++n;
  }
  const double mean = n > 0 ? sum / n : 0.0;
  const double spread = n > 0 ? 2.0 * std::sqrt(std::max(0.0, sum2 / n - mean * mean)) : 0.0;
  // The tolerance never widens beyond the original one.
  const float cos_tau = std::max(cos_tau_max, static_cast<float>(std::cos(std::min(spread, CV_PI))));
  *direction = GrowRegion(seed.index, cols, cos_tau, nb, s);
  if (region.size() < 2) return false;
  *rect = RegionToRect(region, *direction);
  if (Dense(*rect, region.size(), params.density_threshold)) return true;
  // Shrink around the seed: radius from the farther rectangle end, reduced by a quarter each round.
  const cv::Point2d seed_xy(seed.x, seed.y);
  const cv::Point2d e0 = rect->centre + rect->dir * rect->l_min - seed_xy,
                    e1 = rect->centre + rect->dir * rect->l_max - seed_xy;
  double radius2 = std::max(e0.dot(e0), e1.dot(e1));
  while (true) {
    radius2 *= 0.75 * 0.75;
    s->kept.clear();
    for (const RegionPixel& p : region) {
      if (seed_dist2(p) <= radius2) {
        s->kept.push_back(p);
      } else {
        Release(p, s);
      }
    }
    region.swap(s->kept);
    if (region.size() < 2) return false;
    *direction = MeanDirection(region);
    *rect = RegionToRect(region, *direction);
    if (Dense(*rect, region.size(), params.density_threshold)) return true;
  }
}

}  // namespace

void GrowSegments(const cv::Mat& gray, const GrowParams& params, GrowScratch* s, std::vector<Segment>* segments) {
  segments->clear();
  if (gray.rows < 4 || gray.cols < 4) return;
  const float threshold = static_cast<float>(params.gradient_threshold);
  ComputeGradient(gray, threshold, s);
  s->magnitude_base = threshold - 0.5f / kBinsPerUnit;  // class b >= 1 covers [th + (b-1)/4, th + b/4)
  OrderPixels(s);
  const int rows = gray.rows, cols = gray.cols;
  const Neighbourhood nb(cols);
  const float cos_tau = static_cast<float>(std::cos(DegToRad(params.angle_tolerance_deg)));
  const double p_aligned = params.angle_tolerance_deg / 180.0;
  // Number of tests of the a-contrario model: rectangles of N^5/2 positions, widths and angles
  // times the 11 precisions LSD tries.
  const double log_tests = 2.5 * (std::log10(cols) + std::log10(rows)) + std::log10(11.0);
  // A region of k pixels can only be meaningful if p^k alone beats the number of tests.
  const int min_region = std::max(params.min_region_px,
                                  static_cast<int>(std::ceil((log_tests + params.log_eps) / -std::log10(p_aligned))));
  std::vector<RegionPixel>& region = s->region;
  region.reserve(s->order.size());
  for (int seed : s->order) {
    if (!Usable(*s, seed)) continue;
    cv::Point2f direction = GrowRegion(seed, cols, cos_tau, nb, s);
    if (static_cast<int>(region.size()) < min_region) continue;
    Rect r = RegionToRect(region, direction);
    if (!Dense(r, region.size(), params.density_threshold) && !Densify(cols, cos_tau, nb, params, s, &direction, &r)) {
      continue;
    }
    const int k = static_cast<int>(region.size());
    if (k < min_region) continue;
    // Region pixels are aligned by construction and lie inside the rectangle, so k is a lower
    // bound of the aligned count and the test is conservative.
    const double length = r.l_max - r.l_min;
    const int n = std::max(k, static_cast<int>(std::lround((length + 1.0) * r.width)));
    if (-(log_tests + Log10BinomialTail(n, k, p_aligned)) <= params.log_eps) continue;
    const cv::Point2d offset(0.5, 0.5);  // the stencil's centre
    Segment seg;
    seg.p0 = cv::Point2f(r.centre + r.dir * r.l_min + offset);
    seg.p1 = cv::Point2f(r.centre + r.dir * r.l_max + offset);
    seg.width_px = static_cast<float>(r.width);
    segments->push_back(seg);
  }
}

}  // namespace mmvo::internal
