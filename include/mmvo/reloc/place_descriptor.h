// Place recognition without a vocabulary: a global descriptor per image, compared by similarity.
//
// Method (registry name) "thumbnail": the image shrunk to PlaceOptions::width x height grey
// pixels (area averaging over a 1-in-4 subsample of rows and columns), blurred, made zero-mean and unit-norm; the
// similarity of two thumbnails is their dot product, the normalised cross-correlation, in [-1, 1] (as PTAM's
// relocaliser compares small blurred images). Robust to exposure changes (zero mean, unit norm), to small viewpoint
// changes (blur), not to large ones: a place is recognised from roughly where it was seen.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/reloc/reloc_options.h"

namespace mmvo {

class PlaceDescriptor {
 public:
  virtual ~PlaceDescriptor() = default;
  virtual std::string Name() const = 0;
  // The descriptor of an 8-bit image (1 or 3 channels, BGR; InvalidInput otherwise): a row of
  // CV_32F.
  virtual cv::Mat Describe(const cv::Mat& image) const = 0;
  // Similarity of two descriptors of this method: higher is more alike, at most 1.
  virtual double Similarity(const cv::Mat& a, const cv::Mat& b) const = 0;
};

// Unknown method: ConfigError listing the registered names.
std::unique_ptr<PlaceDescriptor> CreatePlaceDescriptor(const PlaceOptions& options);
std::vector<std::string> RegisteredPlaceDescriptors();

}  // namespace mmvo
