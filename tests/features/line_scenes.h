// Images with straight edges of known geometry for the line tests, and the checks that compare
// detected segments with them. Header-only, like synthetic_views.h.
//
// Polygons are filled on an 8x supersampled canvas and averaged down (exact area anti-aliasing),
// so every polygon side is a true edge at sub-pixel precision in full-resolution coordinates
// (pixel centres at integers).
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmvo/features/types.h"

namespace mmvo::test {

struct TrueEdge {
  cv::Point2d a, b;  // endpoints [px]
};

struct EdgeScene {
  cv::Mat gray;                 // CV_8UC1 640x480
  std::vector<TrueEdge> edges;  // every polygon side
};

// Non-overlapping convex quadrilaterals (rotated rectangles and general quads), one per cell of a
// 4 x 3 grid, grey levels at least `min_contrast` from a smoothly shaded background, plus
// Gaussian noise of sigma `noise_sigma` grey levels.
inline EdgeScene MakeEdgeScene(uint64_t seed = 7, double noise_sigma = 3.0, int min_contrast = 50) {
  constexpr int kSuper = 8, kShift = 4;
  const cv::Size size(640, 480);
  cv::RNG rng(seed);
  cv::Mat big(size.height * kSuper, size.width * kSuper, CV_8UC1);
  // Background: a horizontal ramp 100..140, drawn per column at full resolution then enlarged.
  cv::Mat bg(size, CV_8UC1);
  for (int x = 0; x < size.width; ++x) bg.col(x).setTo(100 + 40 * x / size.width);
  cv::resize(bg, big, big.size(), 0, 0, cv::INTER_NEAREST);
  EdgeScene scene;
  const auto to_fixed = [&](cv::Point2d p) {
    // Full-resolution coordinate -> supersampled pixel-centre coordinate, in 1/16 px fixed point.
    const double X = (p.x + 0.5) * kSuper - 0.5, Y = (p.y + 0.5) * kSuper - 0.5;
    return cv::Point(cvRound(X * (1 << kShift)), cvRound(Y * (1 << kShift)));
  };
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      // One draw per statement, y first (argument order is unspecified in C++; this is the order
      // GCC gave the scenes' thresholds): the same scene with every compiler.
      const double dy = rng.uniform(-8.0, 8.0);
      const double dx = rng.uniform(-8.0, 8.0);
      const cv::Point2d centre(80 + 160 * col + dx, 80 + 160 * row + dy);
      std::vector<cv::Point2d> corners;
      if ((row + col) % 2 == 0) {
        const double angle = rng.uniform(0.0, CV_PI), hw = rng.uniform(30.0, 50.0), hh = rng.uniform(25.0, 42.0);
        const cv::Point2d u(std::cos(angle), std::sin(angle)), v(-std::sin(angle), std::cos(angle));
        for (auto [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
          corners.push_back(centre + u * (su * hw) + v * (sv * hh));
        }
      } else {
        // A convex quad: four corners at increasing angles with random radii.
        const double start = rng.uniform(0.0, CV_PI / 2);
        for (int i = 0; i < 4; ++i) {
          const double a = start + i * CV_PI / 2 + rng.uniform(-0.3, 0.3), r = rng.uniform(40.0, 62.0);
          corners.push_back(centre + cv::Point2d(std::cos(a), std::sin(a)) * r);
        }
      }
      std::vector<cv::Point> poly;
      for (const auto& c : corners) poly.push_back(to_fixed(c));
      const int base = 100 + 40 * static_cast<int>(centre.x) / size.width;
      int grey = rng.uniform(0, 256);
      while (std::abs(grey - base) < min_contrast) grey = rng.uniform(0, 256);
      cv::fillPoly(big, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(grey), cv::LINE_8, kShift);
      for (size_t i = 0; i < corners.size(); ++i)
        scene.edges.push_back({corners[i], corners[(i + 1) % corners.size()]});
    }
  }
  cv::Mat clean;
  cv::resize(big, clean, size, 0, 0, cv::INTER_AREA);
  cv::Mat noise(size, CV_16SC1);
  rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
  cv::add(clean, noise, scene.gray, cv::noArray(), CV_8U);
  return scene;
}

// Distance of p from the infinite line through e.a, e.b [px].
inline double LineDistance(const TrueEdge& e, cv::Point2d p) {
  const cv::Point2d d = e.b - e.a;
  return std::abs(d.x * (p.y - e.a.y) - d.y * (p.x - e.a.x)) / std::hypot(d.x, d.y);
}

// Angle between the segment and the edge, ignoring direction [deg].
inline double AngleDiffDeg(const TrueEdge& e, cv::Point2d p, cv::Point2d q) {
  const double a = std::atan2(e.b.y - e.a.y, e.b.x - e.a.x), b = std::atan2(q.y - p.y, q.x - p.x);
  double d = std::fmod(std::abs(a - b), CV_PI);
  return std::min(d, CV_PI - d) * 180.0 / CV_PI;
}

// Fraction of the edge covered by the segment's projection onto it.
inline double Coverage(const TrueEdge& e, cv::Point2d p, cv::Point2d q) {
  const cv::Point2d d = e.b - e.a;
  const double len2 = d.dot(d);
  double t0 = (p - e.a).dot(d) / len2, t1 = (q - e.a).dot(d) / len2;
  if (t0 > t1) std::swap(t0, t1);
  return std::max(0.0, std::min(1.0, t1) - std::max(0.0, t0));
}

inline cv::Point2d StartOf(const cv::line_descriptor::KeyLine& k) { return {k.startPointX, k.startPointY}; }
inline cv::Point2d EndOf(const cv::line_descriptor::KeyLine& k) { return {k.endPointX, k.endPointY}; }

// The true edge a segment lies on: both endpoints within `gate_px` of its line, direction within
// `gate_deg`, and the segment's projection overlapping the edge. -1 when there is none.
inline int EdgeOf(const std::vector<TrueEdge>& edges, const cv::line_descriptor::KeyLine& k, double gate_px = 3.0,
                  double gate_deg = 5.0) {
  int best = -1;
  double best_d = gate_px;
  const cv::Point2d p = StartOf(k), q = EndOf(k);
  for (size_t i = 0; i < edges.size(); ++i) {
    const double d = std::max(LineDistance(edges[i], p), LineDistance(edges[i], q));
    if (d <= best_d && AngleDiffDeg(edges[i], p, q) <= gate_deg && Coverage(edges[i], p, q) > 0) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

}  // namespace mmvo::test
