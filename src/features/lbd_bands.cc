#include "features/lbd_bands.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mmvo::internal {
namespace {

// Band pairs compared bit by bit: all 36 pairs of the 9 bands except the four that join an outer
// band on one side (0, 1) with one on the other (7, 8); 32 pairs x 8 comparisons = 256 bits.
struct BandPairs {
  std::array<std::array<int, 2>, 32> pair{};
  BandPairs() {
    int n = 0;
    for (int i = 0; i < kLbdBands; ++i) {
      for (int j = i + 1; j < kLbdBands; ++j) {
        if (i <= 1 && j >= kLbdBands - 2) continue;
        pair[n++] = {i, j};
      }
    }
  }
};

// Per-row weights of the line support region: global Gaussian over all rows (sigma = half the
// region height) and, for the rows of one band and its two neighbours, the local Gaussian
// (sigma = band width) with which a row also feeds the adjacent bands (LBD's boundary smoothing).
struct Weights {
  std::vector<float> global, local;
  explicit Weights(int band_width) {
    const int rows = kLbdBands * band_width;
    const double centre = (rows - 1) / 2.0, sigma_g = centre;
    for (int h = 0; h < rows; ++h) {
      const double d = h - centre;
      global.push_back(static_cast<float>(std::exp(-d * d / (2 * sigma_g * sigma_g))));
    }
    const double centre_l = (3 * band_width - 1) / 2.0, sigma_l = band_width;
    for (int h = 0; h < 3 * band_width; ++h) {
      const double d = h - centre_l;
      local.push_back(static_cast<float>(std::exp(-d * d / (2 * sigma_l * sigma_l))));
    }
  }
};

// Sum of the positive and negative parts of the gradient projections along one row.
struct RowSums {
  float pos_l = 0, neg_l = 0, pos_o = 0, neg_o = 0;
};

// Central differences of the smoothed image at the pixel nearest to (x, y), clamped to the image.
inline RowSums SumRow(const cv::Mat& img, cv::Point2f start, cv::Point2f step, int count, cv::Point2f dl,
                      cv::Point2f dn) {
  RowSums r;
  const int max_x = img.cols - 2, max_y = img.rows - 2;
  const size_t stride = img.step[0];
  const uint8_t* base = img.ptr<uint8_t>();
  // Positive and negative parts from the sum and the sum of magnitudes: no data-dependent
  // branches (the signs are close to random inside texture, and compilers turn max() into jumps).
  float sum_l = 0, abs_l = 0, sum_o = 0, abs_o = 0;
  float x = start.x, y = start.y;
  for (int k = 0; k < count; ++k, x += step.x, y += step.y) {
    const int xi = std::clamp(cvRound(x), 1, max_x);
    const int yi = std::clamp(cvRound(y), 1, max_y);
    const uint8_t* p = base + yi * stride + xi;
    const float gx = static_cast<float>(p[1] - p[-1]);
    const float gy = static_cast<float>(p[stride] - p[-static_cast<ptrdiff_t>(stride)]);
    const float gl = gx * dl.x + gy * dl.y, go = gx * dn.x + gy * dn.y;
    sum_l += gl;
    abs_l += std::abs(gl);
    sum_o += go;
    abs_o += std::abs(go);
  }
  r.pos_l = 0.5f * (abs_l + sum_l);
  r.neg_l = 0.5f * (abs_l - sum_l);
  r.pos_o = 0.5f * (abs_o + sum_o);
  r.neg_o = 0.5f * (abs_o - sum_o);
  return r;
}

void Describe(const cv::Mat& img, const cv::line_descriptor::KeyLine& k, const BandParams& params,
              const Weights& weights, const BandPairs& pairs, uint8_t* out) {
  const cv::Point2f p0(k.startPointX, k.startPointY), p1(k.endPointX, k.endPointY);
  const float length = std::max(1e-3f, std::hypot(p1.x - p0.x, p1.y - p0.y));
  const cv::Point2f dl = (p1 - p0) / length;
  const cv::Point2f dn(-dl.y, dl.x);  // the normal, as in OpenCV's LBD (towards the darker side)
  const int count = std::clamp(static_cast<int>(std::lround(length)), 1, params.samples_along);
  const cv::Point2f step = dl * (length / count);
  const int w = params.band_width_px, rows = kLbdBands * w;
  // First sample of row 0: half a step in from p0, half the region height to the -dn side.
  const cv::Point2f first = p0 + step * 0.5f - dn * ((rows - 1) / 2.0f);
  // Per band: weighted sums and sums of squares of the four row sums.
  std::array<std::array<float, 4>, kLbdBands> sum{}, sum2{};
  for (int h = 0; h < rows; ++h) {
    const RowSums r = SumRow(img, first + dn * static_cast<float>(h), step, count, dl, dn);
    const float g = weights.global[h];
    const float v[4] = {g * r.pos_l, g * r.neg_l, g * r.pos_o, g * r.neg_o};
    const int band = h / w, in_band = h % w;
    // The row feeds its own band and, with the tails of the local weight, the two adjacent ones.
    const int bands[3] = {band - 1, band, band + 1};
    const float coef[3] = {weights.local[in_band + 2 * w], weights.local[in_band + w], weights.local[in_band]};
    for (int t = 0; t < 3; ++t) {
      if (bands[t] < 0 || bands[t] >= kLbdBands) continue;
      const float c = coef[t], c2 = c * c;
      for (int q = 0; q < 4; ++q) {
        sum[bands[t]][q] += c * v[q];
        sum2[bands[t]][q] += c2 * v[q] * v[q];
      }
    }
  }
  // 8 values per band: means of the four row sums, then their standard deviations. The outer
  // bands have only one neighbour feeding them.
  std::array<float, 8 * kLbdBands> d{};
  for (int b = 0; b < kLbdBands; ++b) {
    const double inv_n = 1.0 / ((b == 0 || b == kLbdBands - 1) ? 2.0 * w : 3.0 * w);
    for (int q = 0; q < 4; ++q) {
      const double mean = sum[b][q] * inv_n;
      d[8 * b + q] = static_cast<float>(mean);
      d[8 * b + 4 + q] = static_cast<float>(std::sqrt(std::max(0.0, sum2[b][q] * inv_n - mean * mean)));
    }
  }
  // Means and deviations are normalised separately, clipped at 0.4 against non-linear
  // illumination changes, and the whole vector renormalised (LBD's normalisation).
  double nm = 0, ns = 0;
  for (int b = 0; b < kLbdBands; ++b) {
    for (int q = 0; q < 4; ++q) {
      nm += d[8 * b + q] * d[8 * b + q];
      ns += d[8 * b + 4 + q] * d[8 * b + 4 + q];
    }
  }
  const float im = nm > 0 ? static_cast<float>(1 / std::sqrt(nm)) : 0.f;
  const float is = ns > 0 ? static_cast<float>(1 / std::sqrt(ns)) : 0.f;
  double n2 = 0;
  for (int b = 0; b < kLbdBands; ++b) {
    for (int q = 0; q < 4; ++q) {
      d[8 * b + q] = std::min(0.4f, d[8 * b + q] * im);
      d[8 * b + 4 + q] = std::min(0.4f, d[8 * b + 4 + q] * is);
    }
  }
  for (float v : d) n2 += v * v;
  const float in = n2 > 0 ? static_cast<float>(1 / std::sqrt(n2)) : 0.f;
  for (float& v : d) v *= in;
  for (int c = 0; c < kLbdBytes; ++c) {
    const float* a = &d[8 * pairs.pair[c][0]];
    const float* b = &d[8 * pairs.pair[c][1]];
    uint8_t byte = 0;
    for (int bit = 0; bit < 8; ++bit) byte |= static_cast<uint8_t>((a[bit] > b[bit]) << bit);
    out[c] = byte;
  }
}

}  // namespace

void ComputeBandDescriptors(const cv::Mat& gray, const std::vector<cv::line_descriptor::KeyLine>& keylines,
                            const BandParams& params, BandScratch* scratch, cv::Mat* descriptors) {
  descriptors->create(static_cast<int>(keylines.size()), kLbdBytes, CV_8UC1);
  if (keylines.empty()) return;
  // The pre-filter of OpenCV's LBD (5x5 Gaussian, sigma 1) before differentiating.
  cv::GaussianBlur(gray, scratch->smoothed, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REPLICATE);
  static_assert(kLbdBands == 9, "the band pair rule yields 32 pairs for 9 bands");
  const BandPairs pairs;
  const Weights weights(params.band_width_px);
  for (size_t i = 0; i < keylines.size(); ++i) {
    Describe(scratch->smoothed, keylines[i], params, weights, pairs, descriptors->ptr<uint8_t>(static_cast<int>(i)));
  }
}

}  // namespace mmvo::internal
