// Segment helpers shared by the line detector variants and the line descriptors: building
// KeyLines consistently, choosing the segments to keep, and refining coarse segments against the
// full-resolution image. Internal to libmmvo.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/line_descriptor.hpp>
#include <vector>

namespace mmvo::internal {

// A detected segment before it becomes a KeyLine. The direction p0 -> p1 follows LSD's
// convention (checked on cv::createLineSegmentDetector output): the brighter side is on the left
// of the direction of travel in image coordinates (x right, y down), i.e. the intensity gradient
// points along (dy, -dx) of the unit direction (dx, dy).
struct Segment {
  cv::Point2f p0, p1;  // endpoints [px] in the full-resolution image
  float width_px = 0;  // width of the line support region [px]
};

float Length(const Segment& s);

// Keeps segments at least `min_length_px` long and, when max_lines > 0, only the `max_lines`
// longest; the survivors are sorted by decreasing length (ties by position, so the order does not
// depend on the detector's internal order).
void SelectSegments(float min_length_px, int max_lines, std::vector<Segment>* segments);

// A KeyLine as OpenCV's line_descriptor module fills it for octave 0: endpoints (also "in
// octave"), angle = atan2(dy, dx) [rad], lineLength [px], numOfPixels (8-connected raster
// length), response = length / max(image width, height), pt = midpoint, size = the area of the
// endpoints' bounding box, octave 0, class_id = `index`.
cv::line_descriptor::KeyLine MakeKeyLine(const Segment& s, int index, cv::Size image_size);

struct RefineParams {
  int search_px = 3;          // edge search range on each side of the coarse line [px]
  int max_samples = 32;       // edge samples along one segment
  float max_residual_px = 1;  // samples farther than this from the first fit are dropped
};

// Moves each segment onto the sub-pixel edge of `gray` (CV_8UC1, full resolution): samples the
// intensity profile across the segment at up to max_samples places, locates the gradient
// extremum of the segment's polarity with a parabola fit and fits a line to those points by
// weighted total least squares (one round of outlier rejection). Endpoints are the coarse ones
// projected onto the fitted line. A segment with too few edge samples keeps its coarse geometry.
// width_px is left alone: a width read off the gradient profile was tried and tracked LSD's
// region width poorly (ratio 1.1 to 2.2 depending on edge blur), the region width does better.
void RefineSegments(const cv::Mat& gray, const RefineParams& params, std::vector<Segment>* segments);

}  // namespace mmvo::internal
