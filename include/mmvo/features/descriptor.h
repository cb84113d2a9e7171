// Point descriptor stage: one verb (Compute), chosen by name from `features.descriptor`.
//
// Adding a descriptor: as for detectors (detector.h), an implementation file plus one entry in the
// descriptor table of src/features/registry.cc.
//
// Contract: Compute() may drop keypoints it cannot describe (e.g. too close to the border) but keeps
// the order of the others and leaves their fields unchanged; on return `descriptors` has exactly
// keypoints->size() rows of DescriptorBytes() CV_8U columns, row i describing (*keypoints)[i]. An
// empty keypoint list gives a 0-row matrix.
//
// "rbrief" (ORB's steered BRIEF, 32 bytes, cv::ORB::compute run on each level of the shared
// pyramid, see frame_images.h) needs from every keypoint:
//   - octave in [0, orb.levels): the pyramid level it was detected at, the pyramid being
//     orb.scale_factor^octave; the test pattern is sampled at that level, so a keypoint whose
//     octave does not match its scale gets a descriptor of the wrong scale;
//   - angle >= 0 [deg]: the steering angle. rBRIEF does not estimate orientation itself;
//     FeatureExtractor assigns the intensity-centroid angle to every unoriented keypoint before
//     describing. angle < 0 is rejected with InvalidInput rather than silently producing
//     unsteered descriptors.
//   - pt at least orb.edge_threshold level pixels inside its level (FrameImages::InsideLevel),
//     otherwise it is dropped.
//   - images built with orb.scale_factor (InvalidInput otherwise).
//
// Thread safety: Compute() is not re-entrant on one instance.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/features/frame_images.h"

namespace mmvo {

struct FeatureOptions;

class DescriptorExtractor {
 public:
  virtual ~DescriptorExtractor() = default;
  virtual std::string Name() const = 0;     // registry name
  virtual int DescriptorBytes() const = 0;  // columns of the descriptor matrix
  // images: those the keypoints were detected on.
  virtual void Compute(const FrameImages& images, std::vector<cv::KeyPoint>* keypoints, cv::Mat* descriptors) = 0;
  // Several keypoint sets of one frame (one per detector) at once: the same result, set by set, as
  // Compute() on each (this default does exactly that); keypoints[i] and descriptors[i] go
  // together. rBRIEF smooths each pyramid level once for all sets instead of once per set.
  virtual void ComputeSets(const FrameImages& images, const std::vector<std::vector<cv::KeyPoint>*>& keypoints,
                           const std::vector<cv::Mat*>& descriptors);
};

// Unknown name: ConfigError listing the registered names.
std::unique_ptr<DescriptorExtractor> CreateDescriptor(const std::string& name, const FeatureOptions& options);
std::vector<std::string> RegisteredDescriptors();

}  // namespace mmvo
