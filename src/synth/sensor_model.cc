#include "mmvo/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <random>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"
#include "synth/texture.h"

namespace mmvo {
namespace {

// Random streams of one image, so that depth and colour noise never share numbers.
enum Stream : uint32_t { kDepthStream = 1, kColorStream = 2 };

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Quantiles of the standard normal at (i + 0.5) / n, rescaled to unit variance. Drawing a random
// index into this table is an exact, fast and platform-independent Gaussian sampler.
std::vector<float> NormalQuantiles(int n) {
  std::vector<double> q(n);
  for (int i = 0; i < n; ++i) {
    const double p = (i + 0.5) / n;
    double lo = -10.0, hi = 10.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (NormalCdf(mid) < p ? lo : hi) = mid;
    }
    q[i] = 0.5 * (lo + hi);
  }
  double var = 0.0;
  for (double x : q) var += x * x;
  const double scale = 1.0 / std::sqrt(var / n);
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(q[i] * scale);
  return out;
}

}  // namespace

void SensorOptions::Visit(OptionVisitor& v) {
  v.Field("min_range_m", &min_range_m, "closer surfaces give no depth [m]", Range::NonNegative());
  v.Field("max_range_m", &max_range_m, "farther surfaces give no depth [m]", Range::Positive());
  v.Field("noise", &noise, "sensor noise, dropout and edge holes on/off");
  v.Field("depth_sigma_base_m", &depth_sigma_base_m, "sigma(z) = base + quad (z - ref)^2 [m]", Range::NonNegative());
  v.Field("depth_sigma_quad_per_m", &depth_sigma_quad_per_m, "quadratic term of sigma(z) [1/m]", Range::NonNegative());
  v.Field("depth_sigma_ref_m", &depth_sigma_ref_m, "distance of the smallest sigma [m]", Range::NonNegative());
  v.Field("depth_dropout", &depth_dropout, "fraction of pixels randomly without depth", Range::Fraction());
  v.Field("depth_edge_ratio", &depth_edge_ratio, "relative depth jump that is a discontinuity", Range::Positive());
  v.Field("depth_edge_hole_px", &depth_edge_hole_px, "width of missing depth at edges [px]", Range::Closed(0, 10));
  v.Field("color_sigma", &color_sigma, "colour noise sigma [8-bit levels]", Range::Closed(0, 50));
}

void SensorOptions::Validate() const {
  SensorOptions copy = *this;
  CheckRanges(VisitOf(&copy), "sensor");
  if (!(max_range_m > min_range_m)) {
    throw ConfigError("sensor.max_range_m: must be greater than sensor.min_range_m");
  }
}

double SensorOptions::DepthSigma(double z_m) const {
  const double dz = z_m - depth_sigma_ref_m;
  return depth_sigma_base_m + depth_sigma_quad_per_m * dz * dz;
}

SensorModel::SensorModel(const SensorOptions& options, double depth_scale)
    : options_(options), depth_scale_(depth_scale), normal_(NormalQuantiles(1 << kNormalBits)) {
  options_.Validate();
  if (!(depth_scale > 0.0)) throw InvalidInput("SensorModel: depth_scale must be positive");
}

cv::Mat SensorModel::Depth(const cv::Mat& depth_m, uint32_t seed) const {
  cv::Mat raw;
  Depth(depth_m, seed, &raw);
  return raw;
}

cv::Mat SensorModel::Color(const cv::Mat& color, double gain, uint32_t seed) const {
  cv::Mat out;
  Color(color, gain, seed, &out);
  return out;
}

void SensorModel::Depth(const cv::Mat& depth_m, uint32_t seed, cv::Mat* raw_out) const {
  if (depth_m.type() != CV_32FC1) throw InvalidInput("SensorModel::Depth: expected CV_32FC1 depth");
  const SensorOptions& o = options_;
  const int w = depth_m.cols, h = depth_m.rows;
  // Holes on the far side of depth discontinuities, like the shadow band of a structured-light or
  // stereo sensor: `depth_edge_hole_px` pixels from the jump into the background.
  cv::Mat holes = cv::Mat::zeros(h, w, CV_8UC1);
  if (o.noise && o.depth_edge_hole_px > 0) {
    const auto ratio = static_cast<float>(o.depth_edge_ratio);
    const int band = o.depth_edge_hole_px;
    // Pixels (v0, u0) and (v0 + dv, u0 + du) are neighbours; on a jump, mark the band behind the
    // farther one, walking away from the nearer one.
    auto mark = [&](int v0, int u0, int dv, int du) {
      const float a = depth_m.at<float>(v0, u0), b = depth_m.at<float>(v0 + dv, u0 + du);
      if (!(std::fabs(a - b) > ratio * std::min(a, b))) return;
      const int sign = a > b ? -1 : 1;
      int v = a > b ? v0 : v0 + dv, u = a > b ? u0 : u0 + du;
      for (int k = 0; k < band && v >= 0 && v < h && u >= 0 && u < w; ++k) {
        holes.at<uint8_t>(v, u) = 1;
        v += sign * dv;
        u += sign * du;
      }
    };
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (u + 1 < w) mark(v, u, 0, 1);
        if (v + 1 < h) mark(v, u, 1, 0);
      }
    }
  }
  raw_out->create(h, w, CV_16UC1);
  cv::Mat& raw = *raw_out;
  const auto dropout_threshold = static_cast<uint32_t>(o.depth_dropout * 4194304.0);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      std::mt19937 rng(synth_detail::Hash(seed, static_cast<uint32_t>(v), kDepthStream));
      const float* z = depth_m.ptr<float>(v);
      const uint8_t* hole = holes.ptr<uint8_t>(v);
      uint16_t* out = raw.ptr<uint16_t>(v);
      for (int u = 0; u < w; ++u) {
        double d = z[u];
        out[u] = 0;
        if (!(d >= o.min_range_m && d <= o.max_range_m)) continue;
        if (o.noise) {
          // One draw: the top 10 bits pick the Gaussian, the low 22 bits decide the dropout.
          const uint32_t r = rng();
          if (hole[u] || (r & 0x3FFFFFu) < dropout_threshold) continue;
          d += o.DepthSigma(d) * Gaussian(r);
        }
        const double units = d * depth_scale_ + 0.5;
        out[u] = units <= 0.0 ? 0 : static_cast<uint16_t>(std::min(units, 65535.0));
      }
    }
  });
}

void SensorModel::Color(const cv::Mat& color, double gain, uint32_t seed, cv::Mat* out_image) const {
  if (color.type() != CV_32FC3) throw InvalidInput("SensorModel::Color: expected CV_32FC3 colour");
  out_image->create(color.size(), CV_8UC3);
  cv::Mat& out = *out_image;
  const float scale = static_cast<float>(255.0 * gain);
  const bool noisy = options_.noise && options_.color_sigma > 0.0;
  const auto sigma = static_cast<float>(options_.color_sigma);
  cv::parallel_for_(cv::Range(0, color.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      std::mt19937 rng(synth_detail::Hash(seed, static_cast<uint32_t>(v), kColorStream));
      const auto* in = color.ptr<cv::Vec3f>(v);
      auto* px = out.ptr<cv::Vec3b>(v);
      for (int u = 0; u < color.cols; ++u) {
        float n[3] = {0.0f, 0.0f, 0.0f};
        if (noisy) {
          // One draw gives the three channels' Gaussians (10 bits each).
          const uint32_t a = rng();
          n[0] = sigma * Gaussian(a);
          n[1] = sigma * Gaussian(a << 10);
          n[2] = sigma * Gaussian(a << 20);
        }
        for (int c = 0; c < 3; ++c) px[u][c] = cv::saturate_cast<uint8_t>(in[u][c] * scale + n[c]);
      }
    }
  });
}

}  // namespace mmvo
