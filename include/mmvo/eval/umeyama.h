// Least-squares similarity between two point sets, Umeyama (1991), "Least-squares estimation of
// transformation parameters between two point patterns", IEEE PAMI 13(4).
#pragma once

#include <vector>

#include "mmvo/core/pose.h"

namespace mmvo {

// p_dst = scale * R * p_src + t.
struct Similarity3 {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;

  Vec3 operator*(const Vec3& p) const { return scale * (R * p) + t; }
  // Applies the similarity to a pose: rotation R * R_pose, position scale * R * t_pose + t.
  Isometry3 Apply(const Isometry3& T) const;
};

struct UmeyamaResult {
  Similarity3 T_dst_src;
  // with_scale was requested but the source points all coincide: the scale is undefined and was
  // left at 1 (the rotation is arbitrary then, too, and does not change the residuals).
  bool scale_degenerate = false;
};

// Minimises sum_i |dst_i - (s R src_i + t)|^2 over R in SO(3), t and (with_scale) s > 0; without
// scale s = 1. Needs src.size() == dst.size() >= 1 (InvalidInput otherwise). With fewer than three
// non-collinear points the rotation is not unique; one minimiser is returned.
UmeyamaResult UmeyamaAlignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale);

}  // namespace mmvo
