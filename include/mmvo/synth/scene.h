// The synthetic indoor scene: a closed room of textured planes with box furniture.
//
// World frame of all synthetic data (scene, trajectories, IMU): right-handed, x along the room's
// 6 m length, y along its 5 m width, z up; the origin is a floor corner, so the room's inside is
// [0, 6] × [0, 5] × [0, 2.8] m. Gravity is g_world = (0, 0, -9.81) m/s².
//
// The furniture layout is fixed (trajectories are designed around it); the seed changes colours,
// textures, posters and the books on the shelf. Textures are procedural (see src/synth/texture.h).
// A Scene is immutable after construction and safe to use from several threads.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/pose.h"

namespace mmvo {

// Axis-aligned box [min, max] in world coordinates [m].
struct SceneBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};

struct SurfaceHit {
  double t = 0.0;      // ray parameter of the hit: point = origin + t * dir
  int primitive = -1;  // -1: the room's walls, floor or ceiling; otherwise an index into boxes()
  int face = 0;        // 2 * axis + 1 for the face at the box's (room's) max coordinate, + 0 at min
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // unit, pointing to the side the ray came from
};

class Scene {
 public:
  static constexpr double kRoomX = 6.0;  // room length [m]
  static constexpr double kRoomY = 5.0;  // room width [m]
  static constexpr double kRoomZ = 2.8;  // room height [m]

  explicit Scene(uint32_t seed = 1);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  uint32_t seed() const { return seed_; }
  Vec3 RoomSize() const { return {kRoomX, kRoomY, kRoomZ}; }
  const std::vector<SceneBox>& boxes() const;
  // Unit vector towards the (directional) light.
  Vec3 LightDirection() const;

  // Nearest surface along origin + t * dir, t > 0; `origin` must be inside the room (then there is
  // always a hit). The second form tests only the boxes listed in `candidates` (plus the room).
  bool Intersect(const Vec3& origin, const Vec3& dir, SurfaceHit* hit) const;
  bool Intersect(const Vec3& origin, const Vec3& dir, const int* candidates, int num_candidates, SurfaceHit* hit) const;

  // Surface colour (BGR in [0, 1]) at a hit before shading, and the shaded colour the camera sees.
  // `footprint_m` is the size of one pixel on the surface; finer texture detail is averaged out.
  cv::Vec3f Albedo(const SurfaceHit& hit, double footprint_m) const;
  cv::Vec3f Radiance(const SurfaceHit& hit, double footprint_m) const;
  // Brightness factor of a surface with this normal (ambient + half-Lambert diffuse), in (0, 1].
  float Shading(const Vec3& normal) const;

  // Whether p is inside the room at least `wall_margin_m` from walls, floor and ceiling and at
  // least `box_margin_m` from every box.
  bool IsFree(const Vec3& p, double wall_margin_m, double box_margin_m) const;

  struct Data;  // opaque: materials and decals, defined in src/synth/scene_data.h

 private:
  uint32_t seed_;
  std::unique_ptr<Data> data_;
};

}  // namespace mmvo
