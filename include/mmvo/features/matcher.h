// Descriptor matching (SPEC §4): keyframe (source) descriptors against current-frame (target)
// descriptors, by Hamming distance, for any binary descriptor (rBRIEF now, LBD later).
//
// Methods (registry names): "brute_force" (exact 2-NN, popcount loop) and "flann_lsh"
// (cv::FlannBasedMatcher over an LSH index, approximate). Adding a method (e.g. multi-index hashing
// for lines) is one implementation file plus one entry in src/features/registry.cc.
//
// Selection rule applied by every method, per target descriptor t with nearest source s1 at d1
// and second-nearest s2 at d2 [bits]:
//   1. d1 <= max_distance;
//   2. ratio test d1 < ratio * d2 (strict: equal distances are ambiguous and rejected even at
//      ratio 1). When the search found only one neighbour (a 1-row source, or LSH finding a
//      single candidate in its buckets) the missing second neighbour is taken to lie at
//      max_distance, i.e. the match must satisfy d1 < ratio * max_distance;
//   3. unique_source: among targets sharing a source, only the smallest distance survives
//      (ties: the lowest target index).
// Matches are returned sorted by target index. An empty source or target gives no matches.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/features/types.h"

namespace mmvo {

// Section `matcher.flann_lsh`.
struct FlannLshOptions {
  int table_number = 12;      // hash tables
  int key_size = 20;          // hash key length [bits]
  int multi_probe_level = 2;  // neighbouring buckets probed (0 = plain LSH)
  int seed = 0;               // seed of the random bit selection of the hash functions

  void Visit(OptionVisitor& v);
};

// The `matcher:` section.
struct MatcherOptions {
  std::string method = "brute_force";  // registry name: brute_force | flann_lsh | mih (lines)
  double ratio = 0.8;                  // Lowe's ratio test threshold best/second best, (0, 1]
  int max_distance = 64;               // reject matches with Hamming distance above this [bits]
  bool unique_source = true;           // keep only the best target per source feature
  FlannLshOptions flann_lsh;           // used by method flann_lsh

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
};

// Thread safety: SetSource() and Match() are not re-entrant on one instance (the LSH search keeps
// scratch state); one matcher per thread.
class DescriptorMatcher {
 public:
  virtual ~DescriptorMatcher() = default;
  virtual std::string Name() const = 0;
  // Builds the search structure over the source (keyframe) descriptors (CV_8U, any number of
  // rows, copied); called once per keyframe. Wrong type: InvalidInput.
  virtual void SetSource(const cv::Mat& source_descriptors) = 0;
  // Applies the selection rule above to every target (current frame) descriptor. Targets must have
  // the source's type and width (InvalidInput otherwise), unless either side is empty.
  virtual std::vector<FeatureMatch> Match(const cv::Mat& target_descriptors) const = 0;
};

// Validates the options; unknown method: ConfigError listing the registered names.
std::unique_ptr<DescriptorMatcher> CreateMatcher(const MatcherOptions& options);
std::vector<std::string> RegisteredMatchers();

}  // namespace mmvo
