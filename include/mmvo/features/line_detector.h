// Line stages: a segment detector and a segment descriptor, chosen by name from
// `features.line_detectors` / `features.line_descriptor`.
//
// Registered (SPEC §3): the detector "lsd" and the descriptor "lbd", each with variants and
// options in line_options.h. Adding another is one implementation file plus one table entry in
// src/features/registry.cc, as for point detectors (detector.h). Lines are matched with the same
// DescriptorMatcher interface as points, created by CreateLineMatcher (line_matcher.h).
//
// Contract: Detect() replaces `lines->keylines` and `lines->widths_px` (same length); keylines
// are octave 0, class_id = index, sorted by decreasing length, directed so that the brighter
// side is on the left of start -> end (LSD's convention, y down), angle = atan2(dy, dx) [rad].
// Compute() may drop segments but keeps keylines, widths_px and descriptor rows aligned (the
// registered "lbd" drops none); it throws InvalidInput for a keyline of another octave or when
// widths_px and keylines differ in length.
// Thread safety: not re-entrant on one instance.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/features/types.h"

namespace mmvo {

struct FeatureOptions;

class LineDetector {
 public:
  virtual ~LineDetector() = default;
  virtual std::string Name() const = 0;
  // gray: CV_8UC1. Fills keylines and widths_px; leaves `detector` and `descriptors` alone.
  virtual void Detect(const cv::Mat& gray, LineFeatures* lines) = 0;
};

class LineDescriptorExtractor {
 public:
  virtual ~LineDescriptorExtractor() = default;
  virtual std::string Name() const = 0;
  virtual int DescriptorBytes() const = 0;
  virtual void Compute(const cv::Mat& gray, LineFeatures* lines) = 0;
};

// Unknown name: ConfigError listing the registered names.
std::unique_ptr<LineDetector> CreateLineDetector(const std::string& name, const FeatureOptions& options);
std::vector<std::string> RegisteredLineDetectors();
std::unique_ptr<LineDescriptorExtractor> CreateLineDescriptor(const std::string& name, const FeatureOptions& options);
std::vector<std::string> RegisteredLineDescriptors();

}  // namespace mmvo
