// Parameters of the Shi–Tomasi "good features to track" detector (section `features.gftt`).
//
// GFTT is single-scale: its keypoints get octave 0 and the fixed size `size_px` until FEF²'s size
// approximation (SPEC §5) replaces it. Orientation comes from the extractor (intensity centroid).
#pragma once

#include "mmvo/core/options.h"

namespace mmvo {

struct GfttOptions {
  int max_features = 500;        // keypoints kept per frame
  double quality_level = 0.01;   // minimum response as a fraction of the frame's best, (0, 1)
  double min_distance_px = 8.0;  // minimum distance between keypoints [px]
  int block_size = 3;            // side of the second-moment window [px]
  bool use_harris = false;       // rank by the Harris measure instead of min(λ1, λ2)
  double harris_k = 0.04;        // Harris sensitivity (use_harris only)
  double size_px = 31.0;         // keypoint size until FEF² estimates it [px] (ORB's octave-0 size)

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
};

}  // namespace mmvo
