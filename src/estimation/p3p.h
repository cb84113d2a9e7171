// Internal to PnP-RANSAC: the minimal absolute-pose solver, three 3D points and their bearing
// rays -> up to four camera poses. The formulation is Persson and Nordberg's "Lambda Twist"
// (ECCV 2018): the three distance constraints |λi yi − λj yj|² = |xi − xj|² are two homogeneous
// conics in Λ = (λ1, λ2, λ3); a root of one cubic makes a combination of them degenerate, which
// factors into two planes through the origin, each leaving one quadratic in λ2/λ3.
#pragma once

#include "mmvo/core/pose.h"

namespace mmvo {
namespace p3p_internal {

// World points `x` and their rays `y` (normalised image coordinates (u, v, 1) or any non-zero
// multiple) in the camera. Writes the poses T_cam_world (p_cam = T x) with every point in front of
// the camera into `poses`; returns how many (0-4). Degenerate input (collinear points, coincident
// rays) gives 0.
int SolveP3P(const Vec3 x[3], const Vec3 y[3], Isometry3 poses[4]);

}  // namespace p3p_internal
}  // namespace mmvo
