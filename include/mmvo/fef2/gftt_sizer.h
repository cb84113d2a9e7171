// FEF²'s GFTT size approximation (SPEC §5, thesis §4.4.1) as a FeatureExtractor step: between
// detection and description, every GFTT keypoint gets the size ApproximateGfttSizes estimates from
// the oFAST keypoints around it, and the ORB pyramid level of that size, so that its rBRIEF patch
// is the approximated size. Fallback sizes are flagged in PointFeatures::size_fallback.
//
// It carries one frame's oFAST mean size to the next (the last fallback), so one sizer serves one
// stream, frames in order.
#pragma once

#include "mmvo/features/extractor.h"
#include "mmvo/features/orb_options.h"
#include "mmvo/fef2/fef2_options.h"
#include "mmvo/fef2/iacc.h"

namespace mmvo {

class GfttSizer : public KeypointSizer {
 public:
  // `orb`: the pyramid (scale_factor, levels), patch_size (the size of a level-0 patch) and
  // edge_threshold of the extractor's configuration; grid and size options from `fef2`.
  GfttSizer(const Fef2Options& fef2, const OrbOptions& orb);

  // Sizes the set named "gftt" from the set named "orb"; without either, does nothing.
  void AssignSizes(const FrameImages& images, std::vector<PointFeatures>* points) override;
  void Reset() { prior_ = GfttSizePrior{}; }

  // Pyramid level whose rBRIEF patch is closest to `size_px`, lowered until `pt` is describable there.
  int OctaveFor(float size_px, const cv::Point2f& pt, const FrameImages& images) const;

 private:
  Fef2Options fef2_;
  OrbOptions orb_;
  GfttSizePrior prior_;
};

}  // namespace mmvo
