#include "mmvo/features/frame_images.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "mmvo/core/error.h"
#include "mmvo/core/timing.h"

namespace mmvo {

FrameImages::FrameImages(const cv::Mat& gray, double scale_factor, int levels) : scale_factor_(scale_factor) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidInput("FrameImages: expected a non-empty CV_8UC1 image, got type " + cv::typeToString(gray.type()));
  }
  if (!(scale_factor > 1.0) || levels < 1) {
    throw InvalidInput("FrameImages: need scale_factor > 1 and levels >= 1, got " + std::to_string(scale_factor) +
                       " and " + std::to_string(levels));
  }
  gray_ = gray;
  sizes_.reserve(levels);
  scales_.reserve(levels);
  sizes_.push_back(gray.size());
  scales_.push_back(1.0);
  for (int k = 1; k < levels; ++k) {
    const double scale = std::pow(scale_factor, k);
    const cv::Size size(cvRound(gray.cols / scale), cvRound(gray.rows / scale));
    if (size.width < 1 || size.height < 1) break;  // a tiny image has fewer usable levels
    sizes_.push_back(size);
    scales_.push_back(scale);
  }
}

void FrameImages::BuildLevels() const {
  const Stopwatch watch;
  levels_.reserve(sizes_.size() - 1);
  const cv::Mat* previous = &gray_;
  for (size_t k = 1; k < sizes_.size(); ++k) {
    cv::Mat level;
    // Resizing the previous level (not level 0) and INTER_LINEAR_EXACT give the levels cv::ORB
    // builds, so oFAST here finds what ORB would find.
    cv::resize(*previous, level, sizes_[k], 0, 0, cv::INTER_LINEAR_EXACT);
    levels_.push_back(level);
    previous = &levels_.back();
  }
  pyramid_ms_.store(watch.ElapsedMs());
}

const cv::Mat& FrameImages::Level(int k) const {
  if (k < 0 || k >= NumLevels()) {
    throw std::out_of_range("FrameImages::Level(" + std::to_string(k) + "): the pyramid has " +
                            std::to_string(NumLevels()) + " levels");
  }
  if (k == 0) return gray_;
  std::call_once(built_, [this] { BuildLevels(); });
  return levels_[k - 1];
}

bool FrameImages::InsideLevel(const cv::Point2f& pt, int octave, int border_px) const {
  if (octave < 0 || octave >= NumLevels()) return false;
  const cv::Size& level = sizes_[octave];
  // The float arithmetic of the rBRIEF stage, so that both agree on points exactly at the border.
  const float inv_scale = static_cast<float>(1.0 / scales_[octave]);
  const float x = pt.x * inv_scale, y = pt.y * inv_scale;
  // Same half-open rule as cv::KeyPointsFilter::runByImageBorder.
  return x >= border_px && y >= border_px && x < level.width - border_px && y < level.height - border_px;
}

}  // namespace mmvo
