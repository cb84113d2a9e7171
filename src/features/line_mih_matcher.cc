// Exact 2-nearest-neighbour search by multi-index hashing (Norouzi et al.), through
// cv::line_descriptor::BinaryDescriptorMatcher: the thesis's line matcher. Its index is built
// once per keyframe in SetSource(). Measured here it is far slower than the brute-force popcount
// loop at the sizes of a frame's line set (see line_matcher.h), which is why it is not the
// default; it is kept for comparison with the thesis.
#include <algorithm>
#include <opencv2/line_descriptor.hpp>
#include <string>

#include "features/factories.h"
#include "features/match_selection.h"
#include "mmvo/core/error.h"

namespace mmvo::internal {
namespace {

// OpenCV's index is fixed to 256-bit codes.
constexpr int kMihBytes = 32;

void CheckMihWidth(const cv::Mat& d, const char* where) {
  if (!d.empty() && d.cols != kMihBytes) {
    throw InvalidInput(std::string(where) + ": multi-index hashing needs 32-byte (256-bit) descriptors, got " +
                       std::to_string(d.cols) + " bytes");
  }
}

class MihMatcher final : public DescriptorMatcher {
 public:
  explicit MihMatcher(const MatcherOptions& options) : options_(options) {}
  std::string Name() const override { return "mih"; }

  void SetSource(const cv::Mat& source_descriptors) override {
    CheckBinaryDescriptors(source_descriptors, "mih SetSource");
    CheckMihWidth(source_descriptors, "mih SetSource");
    source_rows_ = source_descriptors.rows;
    index_ = cv::line_descriptor::BinaryDescriptorMatcher::createBinaryDescriptorMatcher();
    if (source_rows_ == 0) return;
    // The index keeps a pointer-free copy of the codes: add() copies, train() builds the tables.
    index_->add({source_descriptors.clone()});
    index_->train();
  }

  std::vector<FeatureMatch> Match(const cv::Mat& target_descriptors) const override {
    CheckBinaryDescriptors(target_descriptors, "mih Match");
    CheckMihWidth(target_descriptors, "mih Match");
    if (source_rows_ == 0 || target_descriptors.empty() || !index_) return {};
    // OpenCV reads past its results when k exceeds the index size.
    const int k = std::min(2, source_rows_);
    std::vector<std::vector<cv::DMatch>> knn;
    cv::Mat query = target_descriptors.isContinuous() ? target_descriptors : target_descriptors.clone();
    index_->knnMatch(query, knn, k);
    return SelectMatches(NeighboursFromKnn(knn, target_descriptors.rows, source_rows_), source_rows_, options_);
  }

 private:
  MatcherOptions options_;
  int source_rows_ = 0;
  // knnMatch is not const in OpenCV (it may add pending descriptors to the index first); the
  // index is complete after SetSource, so Match() leaves it unchanged.
  cv::Ptr<cv::line_descriptor::BinaryDescriptorMatcher> index_;
};

}  // namespace

std::unique_ptr<DescriptorMatcher> CreateMihMatcher(const MatcherOptions& options) {
  return std::make_unique<MihMatcher>(options);
}

}  // namespace mmvo::internal
