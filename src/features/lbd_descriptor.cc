// The `lbd` line descriptor and its variants (mmvo/features/line_options.h).
#include <opencv2/line_descriptor.hpp>
#include <string>

#include "features/factories.h"
#include "features/lbd_bands.h"
#include "mmvo/core/error.h"

namespace mmvo::internal {
namespace {

class LbdDescriptor final : public LineDescriptorExtractor {
 public:
  explicit LbdDescriptor(const LbdOptions& o) : options_(o) {
    o.Validate();
    bands_.band_width_px = o.band_width_px;
    bands_.samples_along = o.samples_along;
    if (o.variant == "opencv") {
      cv::line_descriptor::BinaryDescriptor::Params params;
      params.numOfOctave_ = 1;  // the keylines are all octave 0: no pyramid beyond the image
      params.widthOfBand_ = o.band_width_px;
      opencv_ = cv::line_descriptor::BinaryDescriptor::createBinaryDescriptor(params);
    }
  }

  std::string Name() const override { return "lbd"; }
  int DescriptorBytes() const override { return kLbdBytes; }

  // Keeps every segment: both variants describe segments that reach outside the image by
  // clamping the samples to the border, as OpenCV does.
  void Compute(const cv::Mat& gray, LineFeatures* lines) override {
    Check(gray, *lines);
    cv::Mat out;
    if (lines->keylines.empty()) {
      // OpenCV prints to stdout and returns nothing for an empty list.
      out.create(0, kLbdBytes, CV_8UC1);
    } else if (opencv_) {
      // OpenCV files keylines by class_id (rows for missing ids stay uninitialised), so describe
      // a copy numbered 0..n-1.
      scratch_ = lines->keylines;
      for (size_t i = 0; i < scratch_.size(); ++i) scratch_[i].class_id = static_cast<int>(i);
      opencv_->compute(gray, scratch_, out);
    } else {
      ComputeBandDescriptors(gray, lines->keylines, bands_, &band_scratch_, &out);
    }
    if (out.rows != static_cast<int>(lines->keylines.size()) || out.cols != kLbdBytes || out.type() != CV_8UC1) {
      throw Error("lbd: computed " + std::to_string(out.rows) + "x" + std::to_string(out.cols) + " descriptors for " +
                  std::to_string(lines->keylines.size()) + " segments");
    }
    lines->descriptors = out;
  }

 private:
  static void Check(const cv::Mat& gray, const LineFeatures& lines) {
    if (gray.empty() || gray.type() != CV_8UC1) {
      throw InvalidInput("lbd: expected a non-empty CV_8UC1 image, got type " + cv::typeToString(gray.type()));
    }
    if (lines.widths_px.size() != lines.keylines.size()) {
      throw InvalidInput("lbd: " + std::to_string(lines.keylines.size()) + " keylines but " +
                         std::to_string(lines.widths_px.size()) + " widths");
    }
    for (size_t i = 0; i < lines.keylines.size(); ++i) {
      // Both variants read the octave-0 endpoints; a pyramid keyline would be described at the
      // wrong scale.
      if (lines.keylines[i].octave != 0) {
        throw InvalidInput("lbd: keyline " + std::to_string(i) + " has octave " +
                           std::to_string(lines.keylines[i].octave) + "; only octave 0 is described");
      }
    }
  }

  LbdOptions options_;
  BandParams bands_;
  BandScratch band_scratch_;
  cv::Ptr<cv::line_descriptor::BinaryDescriptor> opencv_;
  std::vector<cv::line_descriptor::KeyLine> scratch_;
};

}  // namespace

std::unique_ptr<LineDescriptorExtractor> CreateLbdDescriptor(const FeatureOptions& options) {
  return std::make_unique<LbdDescriptor>(options.lbd);
}

}  // namespace mmvo::internal
