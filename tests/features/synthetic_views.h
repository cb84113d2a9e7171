// Two views of a richly textured synthetic plane related by a known homography, for the feature
// tests. Header-only so each test binary stays one file.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmvo/features/types.h"

namespace mmvo::test {

// 640x480 CV_8UC1: blurred noise background with random filled rectangles, circles and lines.
inline cv::Mat MakeTexturedImage(uint64_t seed = 42) {
  cv::RNG rng(seed);
  cv::Mat img(480, 640, CV_8UC1);
  rng.fill(img, cv::RNG::NORMAL, 128, 30);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  // One draw per statement, y first (argument order is unspecified in C++; this is the order GCC
  // gave the views the tests were tuned on): the same image with every compiler.
  auto pt = [&] {
    const int y = rng.uniform(-20, 500);
    const int x = rng.uniform(-20, 660);
    return cv::Point(x, y);
  };
  auto grey = [&] { return cv::Scalar(rng.uniform(0, 256)); };
  for (int i = 0; i < 220; ++i) {
    const cv::Point p = pt();
    const cv::Scalar g = grey();
    const int h = rng.uniform(6, 70);
    const int w = rng.uniform(6, 70);
    cv::rectangle(img, p, p + cv::Point(w, h), g, cv::FILLED);
  }
  for (int i = 0; i < 160; ++i) {
    const cv::Scalar g = grey();
    const int radius = rng.uniform(3, 35);
    const cv::Point c = pt();
    cv::circle(img, c, radius, g, cv::FILLED, cv::LINE_AA);
  }
  for (int i = 0; i < 80; ++i) {
    const int thickness = rng.uniform(1, 4);
    const cv::Scalar g = grey();
    const cv::Point b = pt();
    const cv::Point a = pt();
    cv::line(img, a, b, g, thickness, cv::LINE_AA);
  }
  return img;
}

// Maps first-view pixels to second-view pixels: rotation by 4 deg and scale 1.05 about the image
// centre, then a shift of (12, -7) px.
inline cv::Matx33d TestHomography(double angle_deg = 4.0, double scale = 1.05, cv::Point2d shift = {12, -7}) {
  const cv::Point2d c(319.5, 239.5);
  const double a = angle_deg * CV_PI / 180.0;
  const double ca = scale * std::cos(a), sa = scale * std::sin(a);
  return cv::Matx33d(ca, -sa, c.x + shift.x - (ca * c.x - sa * c.y),  //
                     sa, ca, c.y + shift.y - (sa * c.x + ca * c.y),   //
                     0, 0, 1);
}

// The second view: `first` warped by H, plus independent sensor noise on both views.
struct ViewPair {
  cv::Mat first, second;
  cv::Matx33d H_second_first;
};

inline ViewPair MakeViewPair(const cv::Matx33d& H = TestHomography(), uint64_t seed = 42) {
  ViewPair v;
  v.H_second_first = H;
  const cv::Mat clean = MakeTexturedImage(seed);
  cv::warpPerspective(clean, v.second, cv::Mat(H), clean.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::RNG rng(seed + 1);
  cv::Mat noise(clean.size(), CV_16SC1);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::add(clean, noise, v.first, cv::noArray(), CV_8U);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::Mat warped = v.second;
  v.second = cv::Mat();  // a fresh buffer, not the warped image's
  cv::add(warped, noise, v.second, cv::noArray(), CV_8U);
  return v;
}

inline cv::Point2d Apply(const cv::Matx33d& H, const cv::Point2f& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// Matches whose target keypoint lies within `tol_px` of the H-mapped source keypoint.
inline int CountCorrect(const std::vector<FeatureMatch>& matches, const std::vector<cv::KeyPoint>& source,
                        const std::vector<cv::KeyPoint>& target, const cv::Matx33d& H, double tol_px = 3.0) {
  int correct = 0;
  for (const FeatureMatch& m : matches) {
    const cv::Point2d d = Apply(H, source[m.source].pt) - cv::Point2d(target[m.target].pt);
    if (std::hypot(d.x, d.y) <= tol_px) ++correct;
  }
  return correct;
}

}  // namespace mmvo::test
