// Parameters of ORB's oFAST detector and of the rBRIEF descriptor (section `features.orb`).
//
// The rBRIEF descriptor reads the pyramid parameters (scale_factor, levels, edge_threshold,
// patch_size) from here too: it must describe every keypoint at the pyramid level the keypoint's
// octave names, so detector and descriptor have to agree on the pyramid.
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

struct OrbOptions {
  int max_features = 500;             // keypoints kept per frame (best by score)
  double scale_factor = 1.2;          // pyramid decimation ratio between levels (> 1)
  int levels = 8;                     // pyramid levels
  int fast_threshold = 20;            // FAST intensity threshold [grey levels]
  int edge_threshold = 19;            // border without keypoints [px at each level]
  int patch_size = 31;                // rBRIEF / orientation patch side [px at the keypoint's level]
  std::string score_type = "harris";  // keypoint ranking: harris | fast

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
};

}  // namespace mmvo
