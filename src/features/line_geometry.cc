#include "features/line_geometry.h"

#include <algorithm>
#include <cmath>

namespace mmvo::internal {
namespace {

// Bilinear intensity at (x, y); false outside the area where all four neighbours exist.
inline bool Sample(const cv::Mat& gray, float x, float y, float* value) {
  if (!(x >= 0.f && y >= 0.f && x < gray.cols - 1.f && y < gray.rows - 1.f)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = x - x0, fy = y - y0;
  const uint8_t* r0 = gray.ptr<uint8_t>(y0) + x0;
  const uint8_t* r1 = r0 + gray.step[0];
  const float top = r0[0] + fx * (r0[1] - r0[0]);
  const float bottom = r1[0] + fx * (r1[1] - r1[0]);
  *value = top + fy * (bottom - top);
  return true;
}

struct EdgeSample {
  cv::Point2f point;
  float weight = 0.f;
};

// Weighted total least squares line through `samples`: centroid and unit direction.
bool FitLine(const std::vector<EdgeSample>& samples, cv::Point2f* centre, cv::Point2f* dir) {
  double sw = 0, sx = 0, sy = 0;
  for (const auto& s : samples) {
    sw += s.weight;
    sx += s.weight * s.point.x;
    sy += s.weight * s.point.y;
  }
  if (sw <= 0) return false;
  const double mx = sx / sw, my = sy / sw;
  double cxx = 0, cxy = 0, cyy = 0;
  for (const auto& s : samples) {
    const double dx = s.point.x - mx, dy = s.point.y - my;
    cxx += s.weight * dx * dx;
    cxy += s.weight * dx * dy;
    cyy += s.weight * dy * dy;
  }
  // Principal axis of the 2x2 scatter matrix.
  const double theta = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  *centre = cv::Point2f(static_cast<float>(mx), static_cast<float>(my));
  *dir = cv::Point2f(static_cast<float>(std::cos(theta)), static_cast<float>(std::sin(theta)));
  return true;
}

// Locates the edge across one profile; returns false when there is none of the right polarity
// inside the search range.
bool LocateEdge(const float* derivative, int count, float min_peak, float* offset, float* peak) {
  int best = -1;
  for (int k = 0; k < count; ++k) {
    if (best < 0 || derivative[k] > derivative[best]) best = k;
  }
  // A maximum on the border of the range may belong to an edge outside it.
  if (best <= 0 || best >= count - 1 || derivative[best] < min_peak) return false;
  const float a = derivative[best - 1], b = derivative[best], c = derivative[best + 1];
  const float denom = a - 2 * b + c;
  const float delta = denom < 0 ? 0.5f * (a - c) / denom : 0.f;
  *offset = best + std::clamp(delta, -0.5f, 0.5f);
  *peak = b;
  return true;
}

// Minimum derivative peak for an edge sample [grey levels per px]: below this the position is
// dominated by sensor noise.
constexpr float kMinPeak = 2.f;

struct RefineScratch {
  std::vector<float> intensity, derivative;
  std::vector<EdgeSample> samples, inliers;
};

void RefineOne(const cv::Mat& gray, const RefineParams& p, RefineScratch* scratch, Segment* seg) {
  const cv::Point2f delta = seg->p1 - seg->p0;
  const float length = std::hypot(delta.x, delta.y);
  if (length < 2.f) return;
  const cv::Point2f d = delta / length;
  const cv::Point2f n(d.y, -d.x);  // towards the brighter side (line_geometry.h)
  const int range = p.search_px;
  const int taps = 2 * range + 3;  // intensities at offsets -range-1 .. range+1
  std::vector<float>& intensity = scratch->intensity;
  std::vector<float>& derivative = scratch->derivative;
  intensity.resize(taps);
  derivative.resize(taps - 1);
  std::vector<EdgeSample>& samples = scratch->samples;
  samples.clear();
  const int count = std::clamp(static_cast<int>(length / 2.f), 2, p.max_samples);
  const float margin = std::min(2.f, length / 4.f);
  const float step = (length - 2 * margin) / std::max(1, count - 1);
  for (int i = 0; i < count; ++i) {
    const cv::Point2f c = seg->p0 + d * (margin + i * step);
    bool inside = true;
    for (int k = 0; k < taps && inside; ++k) {
      const float s = static_cast<float>(k - range - 1);
      inside = Sample(gray, c.x + s * n.x, c.y + s * n.y, &intensity[k]);
    }
    if (!inside) continue;
    // derivative[k] sits at offset k - range - 0.5.
    for (int k = 0; k + 1 < taps; ++k) derivative[k] = intensity[k + 1] - intensity[k];
    float offset = 0, peak = 0;
    if (!LocateEdge(derivative.data(), taps - 1, kMinPeak, &offset, &peak)) continue;
    samples.push_back({c + n * (offset - range - 0.5f), peak});
  }
  const size_t min_samples = std::max<size_t>(3, count / 2);
  if (samples.size() < min_samples) return;
  cv::Point2f centre, dir;
  if (!FitLine(samples, &centre, &dir)) return;
  std::vector<EdgeSample>& inliers = scratch->inliers;
  inliers.clear();
  for (const EdgeSample& e : samples) {
    const cv::Point2f r = e.point - centre;
    if (std::abs(r.x * dir.y - r.y * dir.x) <= p.max_residual_px) inliers.push_back(e);
  }
  if (inliers.size() < min_samples || !FitLine(inliers, &centre, &dir)) return;
  if (dir.dot(d) < 0) dir = -dir;
  seg->p0 = centre + dir * (seg->p0 - centre).dot(dir);
  seg->p1 = centre + dir * (seg->p1 - centre).dot(dir);
}

}  // namespace

float Length(const Segment& s) { return std::hypot(s.p1.x - s.p0.x, s.p1.y - s.p0.y); }

void SelectSegments(float min_length_px, int max_lines, std::vector<Segment>* segments) {
  segments->erase(
      std::remove_if(segments->begin(), segments->end(), [&](const Segment& s) { return Length(s) < min_length_px; }),
      segments->end());
  const auto longer = [](const Segment& a, const Segment& b) {
    const float la = Length(a), lb = Length(b);
    if (la != lb) return la > lb;
    if (a.p0.y != b.p0.y) return a.p0.y < b.p0.y;
    return a.p0.x < b.p0.x;
  };
  if (max_lines > 0 && static_cast<int>(segments->size()) > max_lines) {
    std::nth_element(segments->begin(), segments->begin() + max_lines, segments->end(), longer);
    segments->resize(max_lines);
  }
  std::sort(segments->begin(), segments->end(), longer);
}

cv::line_descriptor::KeyLine MakeKeyLine(const Segment& s, int index, cv::Size image_size) {
  cv::line_descriptor::KeyLine k;
  k.startPointX = k.sPointInOctaveX = s.p0.x;
  k.startPointY = k.sPointInOctaveY = s.p0.y;
  k.endPointX = k.ePointInOctaveX = s.p1.x;
  k.endPointY = k.ePointInOctaveY = s.p1.y;
  const float dx = s.p1.x - s.p0.x, dy = s.p1.y - s.p0.y;
  k.lineLength = std::hypot(dx, dy);
  k.angle = std::atan2(dy, dx);
  // The raster length of the segment (what cv::LineIterator counts), which OpenCV's LBD takes as
  // the number of samples along the line.
  k.numOfPixels =
      std::max(std::abs(cvRound(s.p1.x) - cvRound(s.p0.x)), std::abs(cvRound(s.p1.y) - cvRound(s.p0.y))) + 1;
  k.response = k.lineLength / static_cast<float>(std::max(image_size.width, image_size.height));
  k.size = std::abs(dx * dy);
  k.pt = (s.p0 + s.p1) * 0.5f;
  k.octave = 0;
  k.class_id = index;
  return k;
}

void RefineSegments(const cv::Mat& gray, const RefineParams& params, std::vector<Segment>* segments) {
  RefineScratch scratch;
  for (Segment& s : *segments) RefineOne(gray, params, &scratch, &s);
}

}  // namespace mmvo::internal
