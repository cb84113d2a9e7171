#include "features/corner_response.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmvo/core/error.h"

namespace mmvo::internal {
namespace {

// Reflect-101 (cv::BORDER_DEFAULT) for an index one step outside [0, n), n >= 2.
int Reflect101(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

// Products of the 3 x 3 Sobel gradient of row y: xx = dx^2, xy = dx dy, yy = dy^2, unscaled. They
// are integers below 2^24 (|dx|, |dy| <= 1020), and so are the sums of nine of them, so float holds
// them exactly and its (SIMD) multiply needs no 32-bit integer product.
struct ProductRow {
  std::vector<float> xx, xy, yy;
  void Resize(int n) {
    xx.resize(n);
    xy.resize(n);
    yy.resize(n);
  }
};

// Scratch of one call: the vertical smoothing and difference of a row, padded by one entry on each
// side (reflect-101), and the vertical window sums, padded the same way.
struct Scratch {
  std::vector<int32_t> smooth, diff;  // p + 2c + n and n - p, W + 2 entries
  std::vector<float> sxx, sxy, syy;   // vertical 3-row sums, W + 2 entries
};

void GradientProducts(const cv::Mat& gray, int y, Scratch* s, ProductRow* out) {
  const int w = gray.cols, h = gray.rows;
  const uint8_t* p = gray.ptr<uint8_t>(Reflect101(y - 1, h));
  const uint8_t* c = gray.ptr<uint8_t>(y);
  const uint8_t* n = gray.ptr<uint8_t>(Reflect101(y + 1, h));
  int32_t* smooth = s->smooth.data() + 1;
  int32_t* diff = s->diff.data() + 1;
  for (int x = 0; x < w; ++x) {
    smooth[x] = p[x] + 2 * c[x] + n[x];
    diff[x] = n[x] - p[x];
  }
  smooth[-1] = smooth[1];
  smooth[w] = smooth[w - 2];
  diff[-1] = diff[1];
  diff[w] = diff[w - 2];
  float* xx = out->xx.data();
  float* xy = out->xy.data();
  float* yy = out->yy.data();
  for (int x = 0; x < w; ++x) {
    const float dx = static_cast<float>(smooth[x + 1] - smooth[x - 1]);
    const float dy = static_cast<float>(diff[x - 1] + 2 * diff[x] + diff[x + 1]);
    xx[x] = dx * dx;
    xy[x] = dx * dy;
    yy[x] = dy * dy;
  }
}

void VerticalSum(const float* __restrict a, const float* __restrict b, const float* __restrict c, int w,
                 float* __restrict out) {
  for (int x = 0; x < w; ++x) out[x] = a[x] + b[x] + c[x];
}

// lambda_min = s2 ((Sxx + Syy) / 2 - sqrt(((Sxx - Syy) / 2)^2 + Sxy^2)) for the horizontal 3-sums
// of the padded vertical sums (exact: below 2^24 = 9 x 1020^2 rounded up).
void MinEigenRow(const Scratch& s, int w, float s2, float* out) {
  const float* vxx = s.sxx.data();
  const float* vxy = s.sxy.data();
  const float* vyy = s.syy.data();
  const float half = 0.5f * s2;
  int x = 0;
#if CV_SIMD
  const int lanes = cv::v_float32::nlanes;
  const cv::v_float32 vhalf = cv::vx_setall_f32(half), vs2 = cv::vx_setall_f32(s2);
  for (; x + lanes <= w; x += lanes) {
    const cv::v_float32 a = (cv::vx_load(vxx + x) + cv::vx_load(vxx + x + 1) + cv::vx_load(vxx + x + 2)) * vhalf;
    const cv::v_float32 b = (cv::vx_load(vxy + x) + cv::vx_load(vxy + x + 1) + cv::vx_load(vxy + x + 2)) * vs2;
    const cv::v_float32 c = (cv::vx_load(vyy + x) + cv::vx_load(vyy + x + 1) + cv::vx_load(vyy + x + 2)) * vhalf;
    const cv::v_float32 d = a - c;
    cv::v_store(out + x, (a + c) - cv::v_sqrt(d * d + b * b));
  }
#endif
  for (; x < w; ++x) {
    const float a = (vxx[x] + vxx[x + 1] + vxx[x + 2]) * half;
    const float b = (vxy[x] + vxy[x + 1] + vxy[x + 2]) * s2;
    const float c = (vyy[x] + vyy[x + 1] + vyy[x + 2]) * half;
    const float d = a - c;
    out[x] = (a + c) - std::sqrt(d * d + b * b);
  }
}

}  // namespace

void MinEigenResponse3x3(const cv::Mat& gray, cv::Mat* response) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidInput("MinEigenResponse3x3: expected a non-empty CV_8UC1 image, got type " +
                       cv::typeToString(gray.type()));
  }
  if (gray.cols < 3 || gray.rows < 3) {
    cv::cornerMinEigenVal(gray.clone(), *response, 3, 3);  // a copy: an image of its own, as below
    return;
  }
  const int w = gray.cols, h = gray.rows;
  response->create(gray.size(), CV_32F);
  // cv::cornerEigenValsVecs: the derivatives are scaled by 1 / (2^(aperture - 1) * block * 255).
  const double scale = 1.0 / (4.0 * 3.0 * 255.0);
  const float s2 = static_cast<float>(scale * scale);
  Scratch s;
  s.smooth.resize(w + 2);
  s.diff.resize(w + 2);
  s.sxx.resize(w + 2);
  s.sxy.resize(w + 2);
  s.syy.resize(w + 2);
  // Ring of the products of rows y - 1, y, y + 1 (slot = row mod 3); rows outside the image are
  // their reflect-101 rows, which the ring holds already when they are needed.
  std::array<ProductRow, 3> ring;
  for (auto& r : ring) r.Resize(w);
  GradientProducts(gray, 0, &s, &ring[0]);
  GradientProducts(gray, 1, &s, &ring[1]);
  for (int y = 0; y < h; ++y) {
    if (y + 1 < h && y + 1 >= 2) GradientProducts(gray, y + 1, &s, &ring[(y + 1) % 3]);
    const ProductRow& up = ring[Reflect101(y - 1, h) % 3];
    const ProductRow& mid = ring[y % 3];
    const ProductRow& down = ring[Reflect101(y + 1, h) % 3];
    float* vxx = s.sxx.data() + 1;
    float* vxy = s.sxy.data() + 1;
    float* vyy = s.syy.data() + 1;
    VerticalSum(up.xx.data(), mid.xx.data(), down.xx.data(), w, vxx);
    VerticalSum(up.xy.data(), mid.xy.data(), down.xy.data(), w, vxy);
    VerticalSum(up.yy.data(), mid.yy.data(), down.yy.data(), w, vyy);
    vxx[-1] = vxx[1];
    vxx[w] = vxx[w - 2];
    vxy[-1] = vxy[1];
    vxy[w] = vxy[w - 2];
    vyy[-1] = vyy[1];
    vyy[w] = vyy[w - 2];
    MinEigenRow(s, w, s2, response->ptr<float>(y));
  }
}

}  // namespace mmvo::internal
