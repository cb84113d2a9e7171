// rBRIEF (ORB's steered BRIEF) through cv::ORB::compute, run level by level on the shared
// FrameImages pyramid. See descriptor.h for what it needs from the keypoints.
//
// cv::ORB::compute builds (and smooths) its own pyramid from the image it is given. Given one
// pyramid level and keypoints in that level's coordinates with octave 0, it samples exactly the
// pixels it would have sampled in its own pyramid (same levels, frame_images.h), so the only
// pyramid of the frame is the shared one. What is not shared is the 7x7 Gaussian smoothing cv::ORB
// applies to each level before testing: cv::ORB offers no way to pass a smoothed level, and its
// learned test pattern is not public API, so the descriptor cannot be computed without it. What
// can be shared is the call: ComputeSets() gives every detector's keypoints of a level to one
// cv::ORB::compute, so each level is smoothed once a frame (not once per detector), and the levels
// run concurrently.
#include <exception>
#include <opencv2/core/utility.hpp>
#include <string>
#include <utility>

#include "features/factories.h"
#include "features/orb_cv.h"
#include "mmvo/core/error.h"

namespace mmvo::internal {
namespace {

constexpr int kRbriefBytes = 32;

class RbriefDescriptor final : public DescriptorExtractor {
 public:
  explicit RbriefDescriptor(const OrbOptions& options) : options_(options) {
    // One cv::ORB per level: the levels are described concurrently.
    for (int level = 0; level < options_.levels; ++level) orbs_.push_back(MakeSingleLevelCvOrb(options));
  }
  std::string Name() const override { return "rbrief"; }
  int DescriptorBytes() const override { return kRbriefBytes; }

  void Compute(const FrameImages& images, std::vector<cv::KeyPoint>* keypoints, cv::Mat* descriptors) override {
    ComputeSets(images, {keypoints}, {descriptors});
  }

  // All sets' keypoints of a level go to one cv::ORB::compute call, so that the level is smoothed
  // once; a descriptor depends only on its level, position and angle, so the rows are those that
  // set-by-set calls give.
  void ComputeSets(const FrameImages& images, const std::vector<std::vector<cv::KeyPoint>*>& sets,
                   const std::vector<cv::Mat*>& outputs) override {
    if (sets.size() != outputs.size()) {
      throw InvalidInput("rbrief: ComputeSets got " + std::to_string(sets.size()) + " keypoint sets and " +
                         std::to_string(outputs.size()) + " outputs");
    }
    // Global index of keypoint k of set s: offset[s] + k.
    std::vector<size_t> offset(sets.size() + 1, 0);
    for (size_t s = 0; s < sets.size(); ++s) {
      CheckInputs(images, *sets[s]);
      offset[s + 1] = offset[s] + sets[s]->size();
    }
    // Group by level; class_id carries the global index through cv::ORB (which keeps it).
    std::vector<std::vector<cv::KeyPoint>> by_level(options_.levels);
    for (size_t s = 0; s < sets.size(); ++s) {
      for (size_t i = 0; i < sets[s]->size(); ++i) {
        cv::KeyPoint k = (*sets[s])[i];
        const float inv_scale = static_cast<float>(1.0 / images.Scale(k.octave));
        k.pt *= inv_scale;
        k.size *= inv_scale;
        k.octave = 0;
        k.class_id = static_cast<int>(offset[s] + i);
        by_level[(*sets[s])[i].octave].push_back(k);
      }
    }
    std::vector<cv::Mat> level_rows(options_.levels);
    std::vector<std::string> errors(options_.levels);
    cv::parallel_for_(cv::Range(0, options_.levels), [&](const cv::Range& range) {
      for (int level = range.start; level < range.end; ++level) {
        std::vector<cv::KeyPoint>& kps = by_level[level];
        if (kps.empty()) continue;
        cv::Mat d;
        try {
          orbs_[level]->compute(images.Level(level), kps, d);
        } catch (const std::exception& e) {
          errors[level] =
              std::string("rbrief: cv::ORB::compute failed on level ") + std::to_string(level) + ": " + e.what();
          continue;
        }
        if (!kps.empty() && (d.rows != static_cast<int>(kps.size()) || d.cols != kRbriefBytes || d.type() != CV_8U)) {
          errors[level] = "rbrief: cv::ORB::compute returned " + std::to_string(d.rows) + "x" + std::to_string(d.cols) +
                          " descriptors for " + std::to_string(kps.size()) + " keypoints";
        }
        level_rows[level] = d;
      }
    });
    for (const std::string& e : errors) {
      if (!e.empty()) throw Error(e);
    }
    // Global index -> (level, row); -1: cv::ORB dropped it (too close to its level's border).
    std::vector<std::pair<int, int>> row_of(offset.back(), {-1, -1});
    for (int level = 0; level < options_.levels; ++level) {
      for (size_t j = 0; j < by_level[level].size(); ++j)
        row_of[by_level[level][j].class_id] = {level, static_cast<int>(j)};
    }
    // Back to each set's input order, without what cv::ORB dropped.
    for (size_t s = 0; s < sets.size(); ++s) {
      std::vector<cv::KeyPoint>& kps = *sets[s];
      cv::Mat out(static_cast<int>(kps.size()), kRbriefBytes, CV_8U);
      size_t kept = 0;
      for (size_t i = 0; i < kps.size(); ++i) {
        const auto [level, row] = row_of[offset[s] + i];
        if (level < 0) continue;
        level_rows[level].row(row).copyTo(out.row(static_cast<int>(kept)));
        kps[kept++] = kps[i];
      }
      kps.resize(kept);
      // An empty set still gets its 0 x 32 matrix (a 0-row range would lose the columns).
      if (kept == 0) {
        *outputs[s] = cv::Mat(0, kRbriefBytes, CV_8U);
      } else {
        *outputs[s] = kept == static_cast<size_t>(out.rows) ? out : out.rowRange(0, static_cast<int>(kept)).clone();
      }
    }
  }

 private:
  // cv::ORB takes the octave as the pyramid level and the angle as the steering angle without
  // checking them; wrong values give valid-looking but meaningless descriptors.
  void CheckInputs(const FrameImages& images, const std::vector<cv::KeyPoint>& keypoints) const {
    if (images.scale_factor() != options_.scale_factor) {
      throw InvalidInput("rbrief: the frame pyramid has scale factor " + std::to_string(images.scale_factor()) +
                         ", features.orb.scale_factor is " + std::to_string(options_.scale_factor));
    }
    for (size_t i = 0; i < keypoints.size(); ++i) {
      const cv::KeyPoint& k = keypoints[i];
      if (k.octave < 0 || k.octave >= options_.levels || k.octave >= images.NumLevels()) {
        throw InvalidInput("rbrief: keypoint " + std::to_string(i) + " has octave " + std::to_string(k.octave) +
                           ", outside the pyramid [0, " + std::to_string(options_.levels) + ") of features.orb.levels");
      }
      if (!(k.angle >= 0.f)) {
        throw InvalidInput("rbrief: keypoint " + std::to_string(i) +
                           " has no orientation (angle < 0); FeatureExtractor assigns the "
                           "intensity-centroid angle");
      }
    }
  }

  OrbOptions options_;
  std::vector<cv::Ptr<cv::ORB>> orbs_;
};

}  // namespace

std::unique_ptr<DescriptorExtractor> CreateRbriefDescriptor(const FeatureOptions& options) {
  return std::make_unique<RbriefDescriptor>(options.orb);
}

}  // namespace mmvo::internal
