// Feature data passed between the extraction, matching and scoring stages.
//
// Pixel coordinates are those of the (distorted) input image; undistortion is the consumer's job.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/line_descriptor.hpp>
#include <string>
#include <vector>

namespace mmvo {

// One detector's point features on one frame.
struct PointFeatures {
  std::string detector;                 // registry name, e.g. "orb"
  std::vector<cv::KeyPoint> keypoints;  // pt [px], size [px], angle [deg], response, octave set
  cv::Mat descriptors;                  // CV_8U, one row per keypoint (32 bytes for rBRIEF)
  // Per keypoint, 1 when its size is a fallback estimate (FEF²'s GFTT size approximation without
  // enough oFAST features nearby): not suited for mapping. Empty: every size is measured.
  std::vector<unsigned char> size_fallback;
};

// One line detector's segments on one frame (e.g. `lsd`), consumed by line matching and FEF²'s
// clusters. `widths_px` is kept apart from cv::line_descriptor::KeyLine because KeyLine has no width and the IRCC
// cluster region (SPEC §5) needs the detected width.
struct LineFeatures {
  std::string detector;                                // registry name, e.g. "lsd"
  std::vector<cv::line_descriptor::KeyLine> keylines;  // endpoints [px] in the input image
  std::vector<float> widths_px;                        // detected width per segment [px]
  cv::Mat descriptors;                                 // CV_8U, one row per keyline (LBD: 32 bytes)
};

// Everything extracted from one frame.
struct FrameFeatures {
  std::vector<PointFeatures> points;  // one entry per configured detector, in configuration order
  std::vector<LineFeatures> lines;    // one entry per configured line detector (none yet)
  int NumPoints() const;              // keypoints over all point detectors
  int NumLines() const;               // keylines over all line detectors
};

// A correspondence between a source (keyframe) feature and a target (current frame) feature.
// `source` and `target` index rows of the descriptor matrices given to the matcher.
struct FeatureMatch {
  int source = -1;
  int target = -1;
  float distance = 0.f;  // Hamming distance [bits]
};

}  // namespace mmvo
