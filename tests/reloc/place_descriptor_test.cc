// The thumbnail place descriptor on rendered views: one place is similar to itself under an
// exposure change and from a nearby pose, less so to another place; a flat image is like nothing.
#include "mmvo/reloc/place_descriptor.h"

#include <gtest/gtest.h>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

std::vector<cv::Mat> RenderedColour(int frames, int seed) {
  SyntheticOptions o;
  o.frames = frames;
  o.seed = seed;
  SyntheticSequence seq(o);
  std::vector<cv::Mat> out;
  RgbdFrame f;
  while (seq.Next(&f).status == ReadStatus::kOk) out.push_back(f.color.clone());
  return out;
}

TEST(ThumbnailDescriptor, SimilarForOnePlaceLessForAnother) {
  const std::unique_ptr<PlaceDescriptor> d = CreatePlaceDescriptor(PlaceOptions{});
  EXPECT_EQ(d->Name(), "thumbnail");
  const std::vector<cv::Mat> a = RenderedColour(90, 1);
  const std::vector<cv::Mat> b = RenderedColour(1, 7);  // another room (other textures)
  const cv::Mat a0 = d->Describe(a[0]);
  ASSERT_EQ(a0.type(), CV_32F);
  ASSERT_EQ(a0.total(), 40u * 30u);
  EXPECT_NEAR(d->Similarity(a0, a0), 1.0, 1e-5);
  cv::Mat brighter;
  a[0].convertTo(brighter, -1, 1.4, 10.0);
  EXPECT_GT(d->Similarity(a0, d->Describe(brighter)), 0.95) << "exposure changes keep the place";
  const double near = d->Similarity(a0, d->Describe(a[3]));  // 0.1 s later
  const double far = d->Similarity(a0, d->Describe(a[89]));  // 3 s later, elsewhere in the room
  const double other = d->Similarity(a0, d->Describe(b[0]));
  std::printf("similarity: 0.1 s later %.3f, 3 s later %.3f, another room %.3f\n", near, far, other);
  EXPECT_GT(near, 0.8);
  EXPECT_LT(far, near);
  EXPECT_LT(other, near);
}

TEST(ThumbnailDescriptor, FlatImagesAreLikeNothingAndBadInputIsRefused) {
  const std::unique_ptr<PlaceDescriptor> d = CreatePlaceDescriptor(PlaceOptions{});
  const cv::Mat black = d->Describe(cv::Mat::zeros(480, 640, CV_8UC3));
  EXPECT_EQ(cv::countNonZero(black), 0);
  EXPECT_EQ(d->Similarity(black, black), 0.0);
  const cv::Mat grey = d->Describe(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  EXPECT_EQ(d->Similarity(grey, black), 0.0);
  EXPECT_THROW(d->Describe(cv::Mat()), InvalidInput);
  EXPECT_THROW(d->Describe(cv::Mat::zeros(48, 64, CV_16UC1)), InvalidInput);
  EXPECT_THROW(d->Describe(cv::Mat::zeros(48, 64, CV_8UC4)), InvalidInput);
  EXPECT_LT(d->Similarity(black, cv::Mat()), -0.5) << "descriptors of different shapes are unlike";
}

TEST(PlaceDescriptorRegistry, UnknownMethodNamesTheKeyAndTheRegisteredOnes) {
  PlaceOptions o;
  o.method = "dbow";
  try {
    CreatePlaceDescriptor(o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.reloc.place.method"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thumbnail"), std::string::npos) << e.what();
  }
  EXPECT_EQ(RegisteredPlaceDescriptors(), std::vector<std::string>{"thumbnail"});
}

}  // namespace
}  // namespace mmvo
