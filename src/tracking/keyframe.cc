#include "tracking/keyframe.h"

#include <algorithm>
#include <cmath>

#include "mmvo/features/line_matcher.h"

namespace mmvo {

namespace {

// Depth [m] at (u, v) if it is valid and consistent with its 3x3 neighbourhood, else 0.
double ReliableDepth(const RgbdFrame& frame, int u, int v, const DepthOptions& o) {
  const double d = frame.DepthAt(u, v);
  if (d < o.min_depth_m || d > o.max_depth_m) return 0.0;
  double lo = d, hi = d;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const double n = frame.DepthAt(u + du, v + dv);
      if (n <= 0.0) continue;  // a hole beside a valid pixel is not an edge by itself
      lo = std::min(lo, n);
      hi = std::max(hi, n);
    }
  }
  return (hi - lo) / d > o.max_relative_spread ? 0.0 : d;
}

// Depth at (u, v) as above; where the pixel sits on a depth edge, the nearer of the reliable
// depths `offset_px` to either side along (nx, ny).
double EdgeDepth(const RgbdFrame& frame, double x, double y, double nx, double ny, double offset_px,
                 const DepthOptions& o) {
  const double d = ReliableDepth(frame, static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), o);
  if (d > 0.0) return d;
  double best = 0.0;
  for (const double sgn : {-1.0, 1.0}) {
    const double e = ReliableDepth(frame, static_cast<int>(std::lround(x + sgn * offset_px * nx)),
                                   static_cast<int>(std::lround(y + sgn * offset_px * ny)), o);
    if (e > 0.0 && (best == 0.0 || e < best)) best = e;
  }
  return best;
}

Segment3 BackProjectSegment(const cv::line_descriptor::KeyLine& kl, const RgbdFrame& frame, const PinholeCamera& camera,
                            const DepthOptions& o) {
  const Vec2 a(kl.startPointX, kl.startPointY), b(kl.endPointX, kl.endPointY);
  const double length = (b - a).norm();
  Segment3 seg;
  if (length < 1.0) return seg;
  const Vec2 n = Vec2(-(b - a).y(), (b - a).x()) / length;
  const int samples = o.line_samples;
  std::vector<Vec3> pts;
  std::vector<double> ts;
  for (int i = 0; i < samples; ++i) {
    const double t = (i + 0.5) / samples;
    const Vec2 px = a + t * (b - a);
    const double d = EdgeDepth(frame, px.x(), px.y(), n.x(), n.y(), o.line_edge_offset_px, o);
    if (d <= 0.0) continue;
    pts.push_back(camera.BackProject(px, d));
    ts.push_back(t);
  }
  if (static_cast<int>(pts.size()) < o.line_min_samples || ts.back() - ts.front() < 0.5) return seg;
  const Vec3 p0 = pts.front(), p1 = pts.back();
  const Vec3 dir = (p1 - p0).normalized();
  for (const Vec3& p : pts) {
    const double off = ((p - p0) - (p - p0).dot(dir) * dir).norm();
    if (off > o.line_max_offset_m + o.line_max_offset_ratio * p.z()) return seg;  // not one straight 3D line
  }
  seg.start = p0;
  seg.end = p1;
  seg.valid = true;
  return seg;
}

}  // namespace

std::vector<std::vector<Segment3>> BackProjectLines(const FrameFeatures& features, const RgbdFrame& frame,
                                                    const PinholeCamera& camera, const DepthOptions& options,
                                                    int* num_valid) {
  std::vector<std::vector<Segment3>> out(features.lines.size());
  *num_valid = 0;
  if (frame.depth_raw.empty()) return out;
  for (size_t l = 0; l < features.lines.size(); ++l) {
    const auto& kls = features.lines[l].keylines;
    out[l].reserve(kls.size());
    for (const auto& kl : kls) {
      out[l].push_back(BackProjectSegment(kl, frame, camera, options));
      if (out[l].back().valid) ++*num_valid;
    }
  }
  return out;
}

double ReliableDepthAt(const RgbdFrame& frame, const cv::Point2f& px, const DepthOptions& options) {
  if (frame.depth_raw.empty()) return 0.0;
  return ReliableDepth(frame, static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)), options);
}

std::vector<std::vector<Vec3>> BackProjectFeatures(const FrameFeatures& features, const RgbdFrame& frame,
                                                   const PinholeCamera& camera, const DepthOptions& options,
                                                   bool map_size_fallbacks, int* num_valid) {
  std::vector<std::vector<Vec3>> out(features.points.size());
  *num_valid = 0;
  for (size_t s = 0; s < features.points.size(); ++s) {
    const auto& kps = features.points[s].keypoints;
    out[s].assign(kps.size(), Vec3::Zero());
    const auto& fallback = features.points[s].size_fallback;
    for (size_t i = 0; i < kps.size(); ++i) {
      if (!map_size_fallbacks && i < fallback.size() && fallback[i]) continue;
      const int u = static_cast<int>(std::lround(kps[i].pt.x));
      const int v = static_cast<int>(std::lround(kps[i].pt.y));
      const double d = ReliableDepth(frame, u, v, options);
      if (d <= 0.0) continue;
      out[s][i] = camera.BackProject(Vec2(kps[i].pt.x, kps[i].pt.y), d);
      ++*num_valid;
    }
  }
  return out;
}

std::shared_ptr<const Keyframe> MakeKeyframe(const KeyframeCandidate& c, const MatcherOptions& matcher,
                                             const MatcherOptions& line_matcher) {
  auto kf = std::make_shared<Keyframe>();
  kf->frame_index = c.frame_index;
  kf->timestamp_s = c.timestamp_s;
  kf->T_origin_kf = c.T_origin_cam;
  kf->features = c.features;
  kf->points_kf = c.points;
  kf->lines_kf = c.lines;
  kf->num_valid_points = c.num_valid_points;
  for (const auto& set : kf->features.points) {
    auto m = CreateMatcher(matcher);
    m->SetSource(set.descriptors);
    kf->matchers.push_back(std::move(m));
  }
  for (const auto& set : kf->features.lines) {
    auto m = CreateLineMatcher(line_matcher);
    m->SetSource(set.descriptors);
    kf->line_matchers.push_back(std::move(m));
  }
  return kf;
}

}  // namespace mmvo
