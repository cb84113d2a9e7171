#include "mmvo/fef2/gftt_sizer.h"

#include <algorithm>
#include <cmath>

namespace mmvo {

namespace {

PointFeatures* FindSet(std::vector<PointFeatures>* points, const char* name) {
  for (auto& set : *points) {
    if (set.detector == name) return &set;
  }
  return nullptr;
}

}  // namespace

GfttSizer::GfttSizer(const Fef2Options& fef2, const OrbOptions& orb) : fef2_(fef2), orb_(orb) {}

int GfttSizer::OctaveFor(float size_px, const cv::Point2f& pt, const FrameImages& images) const {
  // oFAST keypoints of level k have size patch_size * scale_factor^k.
  const double level = std::log(std::max(size_px, 1.f) / orb_.patch_size) / std::log(images.scale_factor());
  int octave = std::clamp(static_cast<int>(std::lround(level)), 0, images.NumLevels() - 1);
  // One pixel of margin: cv::ORB's far-side border test rounds (see FeatureExtractor::DescribePoints).
  while (octave > 0 && !images.InsideLevel(pt, octave, orb_.edge_threshold + 1)) --octave;
  return octave;
}

void GfttSizer::AssignSizes(const FrameImages& images, std::vector<PointFeatures>* points) {
  PointFeatures* orb = FindSet(points, "orb");
  PointFeatures* gftt = FindSet(points, "gftt");
  if (!orb || !gftt) return;
  const GfttSizes sizes =
      ApproximateGfttSizes(orb->keypoints, gftt->keypoints, images.size().width, images.size().height, fef2_, prior_);
  prior_ = sizes.next;
  gftt->size_fallback.assign(gftt->keypoints.size(), 0);
  for (size_t i = 0; i < gftt->keypoints.size(); ++i) {
    cv::KeyPoint& k = gftt->keypoints[i];
    const int octave = OctaveFor(sizes.sizes_px[i], k.pt, images);
    if (octave != k.octave) k.angle = -1.f;  // to be measured again at the new level
    k.octave = octave;
    // The patch rBRIEF will sample is that level's: report the size that goes with it.
    k.size = static_cast<float>(orb_.patch_size * images.Scale(k.octave));
    gftt->size_fallback[i] = sizes.not_for_mapping[i] ? 1 : 0;
  }
}

}  // namespace mmvo
