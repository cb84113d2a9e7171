#include "mmvo/synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {
namespace {

constexpr int kTile = 16;  // culling tile size [px]
// Rotated-grid 2×2 supersample offsets inside a pixel [px].
constexpr double kSubsamples[4][2] = {{-0.125, -0.375}, {0.375, -0.125}, {0.125, 0.375}, {-0.375, 0.125}};

inline int SurfaceId(const SurfaceHit& h) { return 8 * (h.primitive + 1) + h.face; }

}  // namespace

void RenderOptions::Visit(OptionVisitor& v) {
  v.Field("antialias", &antialias, "supersample pixels on geometric edges (2x2 rotated grid)");
}

void RenderOptions::Validate() const {
  RenderOptions copy = *this;
  CheckRanges(VisitOf(&copy), "render");
}

Renderer::Renderer(const Scene& scene, const PinholeCamera& camera, const RenderOptions& options)
    : scene_(scene), camera_(camera), options_(options) {
  options_.Validate();
  const CameraOptions& c = camera_.options();
  const int w = c.width, h = c.height;
  ray_x_.resize(static_cast<size_t>(w) * h);
  ray_y_.resize(ray_x_.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Vec2 px = camera_.HasDistortion() ? camera_.Undistort(Vec2(u, v)) : Vec2(u, v);
      const double y = (px.y() - c.cy) / c.fy;
      ray_y_[v * w + u] = y;
      ray_x_[v * w + u] = (px.x() - c.cx - c.skew * y) / c.fx;
    }
  }
  tiles_x_ = (w + kTile - 1) / kTile;
  tiles_y_ = (h + kTile - 1) / kTile;
  tile_bounds_.assign(static_cast<size_t>(tiles_x_) * tiles_y_ * 4, 0.0f);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      // One pixel of margin covers the supersample offsets and rounding.
      float* b = &tile_bounds_[(ty * tiles_x_ + tx) * 4];
      b[0] = b[2] = 1e30f;
      b[1] = b[3] = -1e30f;
      for (int v = std::max(0, ty * kTile - 1); v <= std::min(h - 1, (ty + 1) * kTile); ++v) {
        for (int u = std::max(0, tx * kTile - 1); u <= std::min(w - 1, (tx + 1) * kTile); ++u) {
          const auto x = static_cast<float>(ray_x_[v * w + u]), y = static_cast<float>(ray_y_[v * w + u]);
          b[0] = std::min(b[0], x);
          b[1] = std::max(b[1], x);
          b[2] = std::min(b[2], y);
          b[3] = std::max(b[3], y);
        }
      }
    }
  }
}

Vec3 Renderer::Ray(int u, int v, double du, double dv) const {
  const int w = camera_.width(), h = camera_.height();
  const int i = v * w + u;
  if (du == 0.0 && dv == 0.0) return {ray_x_[i], ray_y_[i], 1.0};
  // The ray table is smooth, so a first-order expansion from the neighbours is exact for an ideal
  // pinhole and far below a pixel for a distorted one.
  const int u0 = std::max(u - 1, 0), u1 = std::min(u + 1, w - 1);
  const int v0 = std::max(v - 1, 0), v1 = std::min(v + 1, h - 1);
  const double dxdu = (ray_x_[v * w + u1] - ray_x_[v * w + u0]) / (u1 - u0);
  const double dydu = (ray_y_[v * w + u1] - ray_y_[v * w + u0]) / (u1 - u0);
  const double dxdv = (ray_x_[v1 * w + u] - ray_x_[v0 * w + u]) / (v1 - v0);
  const double dydv = (ray_y_[v1 * w + u] - ray_y_[v0 * w + u]) / (v1 - v0);
  return {ray_x_[i] + du * dxdu + dv * dxdv, ray_y_[i] + du * dydu + dv * dydv, 1.0};
}

std::vector<std::vector<int>> Renderer::CullBoxes(const Isometry3& T_cam_world) const {
  std::vector<std::vector<int>> lists(static_cast<size_t>(tiles_x_) * tiles_y_);
  const auto& boxes = scene_.boxes();
  for (size_t i = 0; i < boxes.size(); ++i) {
    const SceneBox& b = boxes[i];
    float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
    bool straddles = false, visible = false;
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner((k & 1) ? b.max.x() : b.min.x(), (k & 2) ? b.max.y() : b.min.y(),
                        (k & 4) ? b.max.z() : b.min.z());
      const Vec3 p = T_cam_world * corner;
      if (p.z() > 0.0) visible = true;
      if (p.z() < 1e-3) {
        straddles = true;
        continue;
      }
      x0 = std::min(x0, static_cast<float>(p.x() / p.z()));
      x1 = std::max(x1, static_cast<float>(p.x() / p.z()));
      y0 = std::min(y0, static_cast<float>(p.y() / p.z()));
      y1 = std::max(y1, static_cast<float>(p.y() / p.z()));
    }
    if (!visible) continue;  // wholly behind the camera: no ray (z > 0) can reach it
    for (size_t t = 0; t < lists.size(); ++t) {
      const float* tb = &tile_bounds_[t * 4];
      if (straddles || (x0 <= tb[1] && x1 >= tb[0] && y0 <= tb[3] && y1 >= tb[2])) {
        lists[t].push_back(static_cast<int>(i));
      }
    }
  }
  return lists;
}

CleanImages Renderer::Render(const Isometry3& T_world_cam) const {
  CleanImages out;
  Render(T_world_cam, &out);
  return out;
}

void Renderer::Render(const Isometry3& T_world_cam, CleanImages* images) const {
  CheckInside(T_world_cam);
  const std::vector<std::vector<int>> lists = CullBoxes(T_world_cam.inverse());
  Trace([&](int) { return RowView{&T_world_cam, &lists}; }, images);
}

void Renderer::Render(const std::vector<Isometry3>& T_world_cam_rows, CleanImages* images) const {
  const int h = camera_.height();
  if (static_cast<int>(T_world_cam_rows.size()) != h) {
    throw InvalidInput("Renderer: " + std::to_string(T_world_cam_rows.size()) + " row poses for " + std::to_string(h) +
                       " image rows");
  }
  // Culling per band of tile rows: the boxes seen from the band's first or last row's pose.
  std::vector<std::vector<std::vector<int>>> lists(tiles_y_);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    const int first = ty * kTile, last = std::min(h, (ty + 1) * kTile) - 1;
    CheckInside(T_world_cam_rows[first]);
    CheckInside(T_world_cam_rows[last]);
    lists[ty] = CullBoxes(T_world_cam_rows[first].inverse());
    const std::vector<std::vector<int>> more = CullBoxes(T_world_cam_rows[last].inverse());
    for (size_t t = 0; t < more.size(); ++t) {
      std::vector<int>& l = lists[ty][t];
      for (const int b : more[t]) {
        if (std::find(l.begin(), l.end(), b) == l.end()) l.push_back(b);
      }
      std::sort(l.begin(), l.end());
    }
  }
  Trace([&](int v) { return RowView{&T_world_cam_rows[v], &lists[v / kTile]}; }, images);
}

void Renderer::CheckInside(const Isometry3& T_world_cam) const {
  const Vec3 o = T_world_cam.translation();
  if (!scene_.IsFree(o, 0.0, -1.0)) {
    std::ostringstream os;
    os << "Renderer: the camera at (" << o.transpose() << ") m is outside the room";
    throw InvalidInput(os.str());
  }
}

void Renderer::Trace(const std::function<RowView(int)>& row_view, CleanImages* images) const {
  const int w = camera_.width(), h = camera_.height();
  const double fx = camera_.options().fx;
  CleanImages& out = *images;
  out.color.create(h, w, CV_32FC3);
  out.depth_m.create(h, w, CV_32FC1);
  out.surface.create(h, w, CV_32SC1);

  auto trace = [&](const RowView& row, const Vec3& ray_cam, const std::vector<int>& candidates, SurfaceHit* hit) {
    const Vec3 d = row.T_world_cam->linear() * ray_cam;
    scene_.Intersect(row.T_world_cam->translation(), d, candidates.data(), static_cast<int>(candidates.size()), hit);
    // Size of one pixel on the surface: distance over focal length, stretched by the incidence
    // angle (capped so that grazing floors keep some detail).
    const double cos_incidence = std::fabs(hit->normal.dot(d)) / d.norm();
    const double footprint = hit->t / (ray_cam.norm() * fx) / std::max(cos_incidence, 0.2);
    return scene_.Radiance(*hit, footprint);
  };

  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const RowView row = row_view(v);
      const std::vector<std::vector<int>>& lists = *row.lists;
      auto* color = out.color.ptr<cv::Vec3f>(v);
      auto* depth = out.depth_m.ptr<float>(v);
      auto* surface = out.surface.ptr<int>(v);
      for (int u = 0; u < w; ++u) {
        SurfaceHit hit;
        color[u] = trace(row, Ray(u, v, 0.0, 0.0), lists[(v / kTile) * tiles_x_ + u / kTile], &hit);
        // The camera ray is (x, y, 1), so the ray parameter is the depth along the optical axis.
        depth[u] = static_cast<float>(hit.t);
        surface[u] = SurfaceId(hit);
      }
    }
  });
  if (!options_.antialias) return;

  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const RowView row = row_view(v);
      const std::vector<std::vector<int>>& lists = *row.lists;
      const int* s = out.surface.ptr<int>(v);
      const int* up = out.surface.ptr<int>(std::max(v - 1, 0));
      const int* down = out.surface.ptr<int>(std::min(v + 1, h - 1));
      auto* color = out.color.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        const int id = s[u];
        const bool edge = id != up[u] || id != down[u] || (u > 0 && id != s[u - 1]) || (u + 1 < w && id != s[u + 1]);
        if (!edge) continue;
        // Depth keeps the centre sample: a depth sensor does not blend surfaces.
        cv::Vec3f sum(0, 0, 0);
        for (const auto& off : kSubsamples) {
          SurfaceHit hit;
          sum += trace(row, Ray(u, v, off[0], off[1]), lists[(v / kTile) * tiles_x_ + u / kTile], &hit);
        }
        color[u] = sum * 0.25f;
      }
    }
  });
}

}  // namespace mmvo
