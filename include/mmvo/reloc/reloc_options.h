// Options of relocalisation and the keyframe database (YAML: section `tracker.reloc`).
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

// Section `tracker.reloc.place`: the global image descriptor that finds the keyframes seeing the
// same place as a frame (reloc/place_descriptor.h).
struct PlaceOptions {
  std::string method = "thumbnail";  // registry name (RegisteredPlaceDescriptors)
  int width = 40;                    // thumbnail size [px]
  int height = 30;
  double blur_sigma = 1.5;  // Gaussian blur of the thumbnail [thumbnail px]; 0 = none

  void Visit(OptionVisitor& v);
};

// Section `tracker.reloc`.
struct RelocOptions {
  bool enabled = true;
  // Also attempt on frames whose visual tracking failed but whose pose is still predicted (not
  // only once tracking is lost): a kidnapped camera relocalises at once.
  bool while_predicted = true;
  double max_wait_s = 5.0;         // lost this long without relocalising: a new origin starts [s]
  int max_candidates = 4;          // database keyframes verified per attempt, most similar first
  double min_similarity = 0.2;     // place similarity below this: not a candidate
  double ratio = 0.8;              // descriptor matching: ratio test best / second best
  int max_distance = 64;           // descriptor matching: largest Hamming distance [bits]
  int ransac_iterations = 400;     // PnP-RANSAC hypotheses per candidate
  double max_reprojection_px = 3;  // PnP inlier threshold [px]
  int min_inliers = 30;            // PnP inliers a candidate needs
  double min_inlier_ratio = 0.25;  // ... as a share of its matches
  // Depth check: of the candidate's points that project into the frame at the found pose where the
  // frame has depth, the share whose measured depth agrees (within depth_tolerance_m x max(1, z))
  // among those that agree or lie in front of the measurement (a point the frame sees through).
  double min_depth_agreement = 0.6;
  double depth_tolerance_m = 0.05;
  int seed = 11;                 // RANSAC sampling seed
  double max_memory_mb = 256.0;  // the keyframe database's bound; least used, then oldest, go first
  PlaceOptions place;

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (tracker.reloc.<key>)
};

}  // namespace mmvo
