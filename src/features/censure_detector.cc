// CenSurE, Center Surround Extrema (Agrawal, Konolige, Blas, ECCV 2008; SPEC §3), implemented here
// because this platform's OpenCV has no xfeatures2d. Steps and the choices made:
//   1. filters: bi-level centre-surround filters (box or star, censure_filters.h) at scales
//      n = 1..num_scales (the paper's 1..7), inner half size n, outer 2n, all computed at full
//      resolution from integral images, responses normalised to grey levels so scales compare;
//   2. extrema: a pixel is a candidate when |response| >= response_threshold and it is a strict
//      maximum (bright blob) or minimum (dark blob) of its 3 x 3 x 3 scale-space neighbourhood.
//      Only the interior scales n = 2..num_scales-1 can be extrema (their scale neighbours exist);
//   3. line suppression: the gradient second-moment matrix M (central differences) summed over the
//      outer box of the scale, (2·2n+1)² px; candidates on edges, where one principal curvature
//      dominates, are rejected when tr(M)² / det(M) > (r + 1)² / r, r = line_threshold (the
//      Harris-type test of the paper, as Lowe's edge test);
//   4. the strongest candidates (by |response|) that pass 3 and lie inside the descriptor border of
//      their octave are kept, at most max_keypoints.
// A keypoint's size is the outer filter side 4n+1 [px]; its octave is the ORB pyramid level whose
// 31-px rBRIEF patch is nearest (in log scale) to descriptor_patch_ratio x size, so rBRIEF
// describes larger blobs on coarser levels. Orientation is assigned by the extractor (intensity
// centroid at that octave).
#include <cmath>

#include "features/censure_filters.h"
#include "features/factories.h"
#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void CensureOptions::Visit(OptionVisitor& v) {
  v.Field("max_features", &max_features, "keypoints kept per frame", Range::AtLeast(1));
  v.Field("shape", &shape, "bi-level filter shape", {"star", "box"});
  v.Field("num_scales", &num_scales, "filter scales n = 1..num_scales", Range::Closed(3, 16));
  v.Field("response_threshold", &response_threshold, "min |centre - surround| [grey levels]", Range::NonNegative());
  v.Field("line_threshold", &line_threshold, "max principal curvature ratio", Range::AtLeast(1.0));
  v.Field("descriptor_patch_ratio", &descriptor_patch_ratio, "rBRIEF patch / keypoint size (octave choice)",
          Range::Positive());
}

void CensureOptions::Validate() const {
  CensureOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.censure");
}

namespace internal {
namespace {

class CensureDetector final : public FeatureDetector {
 public:
  CensureDetector(const CensureOptions& options, const OrbOptions& orb)
      : o_(options), orb_(orb), scales_(MakeCensureScales(options.num_scales, options.shape == "star")) {
    for (const CensureScale& s : scales_) margin_ = std::max(margin_, s.margin);
    const double r = o_.line_threshold;
    max_edge_ratio_ = (r + 1.0) * (r + 1.0) / r;
  }
  std::string Name() const override { return "censure"; }
  int MaxFeatures() const override { return o_.max_features; }

  void Detect(const FrameImages& images, int max_keypoints, std::vector<cv::KeyPoint>* keypoints) override {
    keypoints->clear();
    const cv::Mat& gray = images.gray();
    if (gray.cols <= 2 * margin_ + 2 || gray.rows <= 2 * margin_ + 2 || max_keypoints <= 0) return;
    integrals_.Compute(gray, o_.shape == "star");
    std::vector<CensureExtremum> candidates =
        FindCensureExtrema(integrals_, scales_, margin_, static_cast<float>(o_.response_threshold));
    std::stable_sort(candidates.begin(), candidates.end(), [](const CensureExtremum& a, const CensureExtremum& b) {
      return std::abs(a.value) > std::abs(b.value);
    });
    for (const CensureExtremum& c : candidates) {
      if (static_cast<int>(keypoints->size()) >= max_keypoints) break;
      const CensureScale& sc = scales_[c.scale];
      const float size = 2.f * sc.outer_box + 1.f;
      const int octave = OctaveFor(size, images.NumLevels());
      const cv::Point2f pt(static_cast<float>(c.x), static_cast<float>(c.y));
      if (!images.InsideLevel(pt, octave, orb_.edge_threshold)) continue;
      if (OnEdge(gray, c.x, c.y, sc.outer_box)) continue;
      keypoints->emplace_back(pt, size, -1.f, std::abs(c.value), octave);
    }
  }

 private:
  int OctaveFor(float size, int levels) const {
    const double patch = o_.descriptor_patch_ratio * size;
    const int k = static_cast<int>(std::lround(std::log(patch / orb_.patch_size) / std::log(orb_.scale_factor)));
    return std::clamp(k, 0, std::min(levels, orb_.levels) - 1);
  }

  // Edge test on the gradient second-moment matrix over the (2h+1)² window; the window lies inside
  // the image because candidates are at least margin_ > h + 1 px from the border.
  bool OnEdge(const cv::Mat& gray, int x, int y, int h) const {
    double a = 0, b = 0, c = 0;
    for (int v = y - h; v <= y + h; ++v) {
      const uint8_t* up = gray.ptr<uint8_t>(v - 1);
      const uint8_t* mid = gray.ptr<uint8_t>(v);
      const uint8_t* down = gray.ptr<uint8_t>(v + 1);
      for (int u = x - h; u <= x + h; ++u) {
        const int ix = mid[u + 1] - mid[u - 1], iy = down[u] - up[u];
        a += ix * ix;
        b += iy * iy;
        c += ix * iy;
      }
    }
    const double det = a * b - c * c, trace = a + b;
    return det <= 0.0 || trace * trace > max_edge_ratio_ * det;
  }

  CensureOptions o_;
  OrbOptions orb_;
  std::vector<CensureScale> scales_;
  int margin_ = 0;
  double max_edge_ratio_ = 0.0;
  CensureIntegrals integrals_;  // scratch, reused across frames
};

}  // namespace

std::unique_ptr<FeatureDetector> CreateCensureDetector(const FeatureOptions& options) {
  return std::make_unique<CensureDetector>(options.censure, options.orb);
}

}  // namespace internal
}  // namespace mmvo
