// RGB-D sensor model applied to noise-free renders: depth range limits, axial depth noise that
// grows with the square of the distance (Kinect / RealSense-like), quantisation to depth units,
// random dropout, holes along depth discontinuities, and colour noise with an exposure gain.
//
// All randomness comes from the seed passed per image (std::mt19937 per row, seeded from the seed
// and the row), so an image is the same whatever the order or threads it is made in.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/options.h"

namespace mmvo {

struct SensorOptions {
  double min_range_m = 0.3;                // closer surfaces read 0 (no measurement) [m]
  double max_range_m = 6.0;                // farther surfaces read 0 [m]
  bool noise = true;                       // master switch for everything below
  double depth_sigma_base_m = 0.0012;      // axial sigma(z) = base + quad * (z - ref)^2 [m]
  double depth_sigma_quad_per_m = 0.0019;  // quadratic coefficient of sigma(z) [1/m]
  double depth_sigma_ref_m = 0.4;          // distance of the smallest sigma [m]
  double depth_dropout = 0.005;            // fraction of valid pixels randomly missing
  double depth_edge_ratio = 0.03;          // depth jump to a neighbour, relative, that is an edge
  int depth_edge_hole_px = 2;              // width of the missing band at edges [px] (0 = none)
  double color_sigma = 2.0;                // colour noise per channel [8-bit levels]

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
  // Axial depth noise sigma at distance z [m].
  double DepthSigma(double z_m) const;
};

class SensorModel {
 public:
  SensorModel(const SensorOptions& options, double depth_scale);

  // Clean depth (CV_32FC1, metres) -> raw depth (CV_16UC1, `depth_scale` units per metre, 0 =
  // none). *raw is reallocated only when its size or type differs.
  void Depth(const cv::Mat& depth_m, uint32_t seed, cv::Mat* raw) const;
  // Clean colour (CV_32FC3, [0, 1]) times `gain` -> CV_8UC3 with noise (saturating).
  void Color(const cv::Mat& color, double gain, uint32_t seed, cv::Mat* out) const;

  cv::Mat Depth(const cv::Mat& depth_m, uint32_t seed) const;
  cv::Mat Color(const cv::Mat& color, double gain, uint32_t seed) const;

  const SensorOptions& options() const { return options_; }
  double depth_scale() const { return depth_scale_; }

 private:
  float Gaussian(uint32_t bits) const { return normal_[bits >> (32 - kNormalBits)]; }

  static constexpr int kNormalBits = 10;
  SensorOptions options_;
  double depth_scale_;
  std::vector<float> normal_;  // standard normal quantiles, indexed by random bits
};

}  // namespace mmvo
