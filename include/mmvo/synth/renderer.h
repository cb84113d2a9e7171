// Ray-casting renderer of a synthetic Scene: noise-free colour and depth for a camera pose.
//
// One ray per pixel centre through the camera model (distortion included, via a per-pixel ray
// table), intersected with the room and the boxes that a per-frame tile culling leaves as
// candidates. Pixels on geometric edges (where the surface id changes) are re-rendered with a 2×2
// rotated-grid supersample; texture edges are antialiased inside the texture functions. Rows are
// rendered with cv::parallel_for_. Sensor noise is added afterwards by SensorModel
// (sensor_model.h).
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"
#include "mmvo/synth/scene.h"

namespace mmvo {

struct RenderOptions {
  bool antialias = true;  // supersample pixels on geometric edges

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// Noise-free images of one view.
struct CleanImages {
  cv::Mat color;    // CV_32FC3, BGR in [0, 1]
  cv::Mat depth_m;  // CV_32FC1, z of the visible surface along the optical axis [m], every pixel
  cv::Mat surface;  // CV_32SC1, id of the visible face: 8 * (primitive + 1) + face
};

class Renderer {
 public:
  // Keeps a reference to `scene`, which must outlive the renderer.
  Renderer(const Scene& scene, const PinholeCamera& camera, const RenderOptions& options = {});

  // Renders the view of a camera at T_world_cam (camera-to-world); throws InvalidInput when the
  // camera is outside the room. Thread-safe (const); parallel inside. The second form reuses the
  // buffers of *out when they have the right size (fresh buffers cost page faults every frame).
  CleanImages Render(const Isometry3& T_world_cam) const;
  void Render(const Isometry3& T_world_cam, CleanImages* out) const;
  // A rolling-shutter view: row v is seen from T_world_cam_rows[v] (one pose per image row). Throws
  // InvalidInput for a pose count other than the image height or a pose outside the room.
  void Render(const std::vector<Isometry3>& T_world_cam_rows, CleanImages* out) const;

  const PinholeCamera& camera() const { return camera_; }
  const Scene& scene() const { return scene_; }

 private:
  // Normalised ray (x, y, 1) of a point inside pixel (u, v), offset (du, dv) from its centre.
  Vec3 Ray(int u, int v, double du, double dv) const;
  // Boxes that may be seen in each tile of the image, for this pose.
  std::vector<std::vector<int>> CullBoxes(const Isometry3& T_cam_world) const;
  void CheckInside(const Isometry3& T_world_cam) const;  // throws InvalidInput outside the room
  // What one image row is rendered with: its camera pose and the per-tile candidate boxes.
  struct RowView {
    const Isometry3* T_world_cam;
    const std::vector<std::vector<int>>* lists;
  };
  // Traces every pixel (then antialiases geometric edges), row v with row_view(v).
  void Trace(const std::function<RowView(int)>& row_view, CleanImages* out) const;

  const Scene& scene_;
  PinholeCamera camera_;
  RenderOptions options_;
  std::vector<double> ray_x_, ray_y_;  // per pixel, normalised image coordinates of its centre
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<float> tile_bounds_;  // per tile: min x, max x, min y, max y of its rays (+1 px)
};

}  // namespace mmvo
