// Parameters of the CenSurE detector (Agrawal, Konolige, Blas, ECCV 2008; section
// `features.censure`). The method and the choices made are described in
// src/features/censure_detector.cc.
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

struct CensureOptions {
  int max_features = 500;               // keypoints kept per frame
  std::string shape = "star";           // bi-level filter: star (box + 45° box) | box (difference of boxes)
  int num_scales = 7;                   // filters n = 1..num_scales; extrema at n = 2..num_scales-1
  double response_threshold = 6.0;      // min |inner mean - surround mean| [grey levels]
  double line_threshold = 10.0;         // max ratio of principal curvatures (edge rejection)
  double descriptor_patch_ratio = 3.0;  // rBRIEF patch side / keypoint size: picks the octave

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
};

}  // namespace mmvo
