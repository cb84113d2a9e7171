// Per-frame image data shared by every point stage of one extraction (SPEC §3): the grey image and
// its scale pyramid, built once per frame and read by all detectors, the orientation step and the
// descriptor.
//
// The pyramid is ORB's: level k is level k-1 resized (bilinear) to round(size / scale_factor^k),
// so a keypoint of octave k, at level-0 position p, sits at p / Scale(k) in Level(k). Detectors
// that search the pyramid (oFAST) and the rBRIEF descriptor, which samples its test pattern at the
// keypoint's level, therefore see the same pixels (the levels come from `features.orb`).
//
// Levels above 0 are built on the first call of Level(k > 0), by whichever thread makes it (the
// others wait for it): in FeatureExtractor that is the oFAST job, so that the pyramid is built
// while the other detectors, which read only the grey image, run beside it. Sizes, scales and
// InsideLevel need no level. Safe to read from several threads at once; not copyable.
#pragma once

#include <atomic>
#include <mutex>
#include <opencv2/core.hpp>
#include <vector>

namespace mmvo {

class FrameImages {
 public:
  // gray: CV_8UC1, non-empty (InvalidInput otherwise); it is shared, not copied. scale_factor > 1,
  // levels >= 1 (InvalidInput otherwise).
  FrameImages(const cv::Mat& gray, double scale_factor, int levels);
  FrameImages(const FrameImages&) = delete;
  FrameImages& operator=(const FrameImages&) = delete;

  const cv::Mat& gray() const { return gray_; }
  cv::Size size() const { return gray_.size(); }
  int NumLevels() const { return static_cast<int>(sizes_.size()); }
  // Level k (0: the grey image); k outside [0, NumLevels()) throws std::out_of_range.
  const cv::Mat& Level(int k) const;
  cv::Size LevelSize(int k) const { return sizes_.at(k); }
  double Scale(int k) const { return scales_.at(k); }  // level-0 px per level-k px
  double scale_factor() const { return scale_factor_; }
  // True when level-0 point `pt` lies at least `border_px` level pixels inside Level(octave) (the
  // test rBRIEF applies before describing; octave outside the pyramid: false).
  bool InsideLevel(const cv::Point2f& pt, int octave, int border_px) const;
  // Time the levels above 0 took to build [ms]; 0 while none was asked for.
  double PyramidMs() const { return pyramid_ms_.load(); }

 private:
  void BuildLevels() const;

  cv::Mat gray_;
  std::vector<cv::Size> sizes_;
  std::vector<double> scales_;
  double scale_factor_;
  mutable std::once_flag built_;
  mutable std::vector<cv::Mat> levels_;  // levels 1.. once built (index k - 1)
  mutable std::atomic<double> pyramid_ms_{0.0};
};

}  // namespace mmvo
