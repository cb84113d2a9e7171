#include "mmvo/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "synth/scene_data.h"

namespace mmvo {
namespace {

constexpr double kRoom[3] = {Scene::kRoomX, Scene::kRoomY, Scene::kRoomZ};

// Surface coordinates of a face: the two world axes other than the face's normal axis, with "v"
// pointing up on vertical faces so that posters and doors stand upright.
inline void FaceAxes(int axis, int* ua, int* va) {
  *ua = axis == 0 ? 1 : 0;
  *va = axis == 2 ? 1 : 2;
}

}  // namespace

Scene::Scene(uint32_t seed) : seed_(seed), data_(std::make_unique<Data>()) {
  synth_detail::BuildRoom(seed, data_.get());
  for (size_t i = 0; i < data_->boxes.size(); ++i) data_->all_boxes.push_back(static_cast<int>(i));
}

Scene::~Scene() = default;

const std::vector<SceneBox>& Scene::boxes() const { return data_->boxes; }

Vec3 Scene::LightDirection() const { return Vec3(0.5, 0.3, 0.8).normalized(); }

bool Scene::Intersect(const Vec3& origin, const Vec3& dir, SurfaceHit* hit) const {
  const std::vector<int>& all = data_->all_boxes;
  return Intersect(origin, dir, all.data(), static_cast<int>(all.size()), hit);
}

bool Scene::Intersect(const Vec3& o, const Vec3& d, const int* candidates, int num_candidates, SurfaceHit* hit) const {
  double inv[3];
  for (int a = 0; a < 3; ++a) inv[a] = d[a] != 0.0 ? 1.0 / d[a] : 0.0;
  // The room is closed: the ray leaves it through the first wall plane it reaches.
  double best = std::numeric_limits<double>::infinity();
  int face = -1, primitive = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    const double t = ((d[a] > 0.0 ? kRoom[a] : 0.0) - o[a]) * inv[a];
    if (t < best) {
      best = t;
      face = 2 * a + (d[a] > 0.0 ? 1 : 0);
    }
  }
  if (face < 0 || !(best > 0.0)) return false;
  // Slab test per candidate box; only entries in front of the origin count (a camera inside a box
  // sees through it rather than seeing nothing).
  const SceneBox* boxes = data_->boxes.data();
  for (int k = 0; k < num_candidates; ++k) {
    const SceneBox& b = boxes[candidates[k]];
    double tmin = 0.0, tmax = best;
    int entry = -1;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (d[a] == 0.0) {
        miss = o[a] < b.min[a] || o[a] > b.max[a];
        continue;
      }
      double t0 = (b.min[a] - o[a]) * inv[a], t1 = (b.max[a] - o[a]) * inv[a];
      int f0 = 2 * a, f1 = 2 * a + 1;
      if (inv[a] < 0.0) {
        std::swap(t0, t1);
        std::swap(f0, f1);
      }
      if (t0 > tmin) {
        tmin = t0;
        entry = f0;
      }
      tmax = std::min(tmax, t1);
      miss = tmin > tmax;
    }
    if (miss || entry < 0) continue;
    best = tmin;
    face = entry;
    primitive = candidates[k];
  }
  hit->t = best;
  hit->primitive = primitive;
  hit->face = face;
  hit->point = o + best * d;
  const int axis = face / 2;
  const double sign = (face % 2 == 1) == (primitive >= 0) ? 1.0 : -1.0;  // room normals face inwards
  hit->normal = Vec3::Zero();
  hit->normal[axis] = sign;
  return true;
}

cv::Vec3f Scene::Albedo(const SurfaceHit& hit, double footprint_m) const {
  const int axis = hit.face / 2;
  int ua = 0, va = 0;
  FaceAxes(axis, &ua, &va);
  const float fp = static_cast<float>(footprint_m);
  if (hit.primitive < 0) {
    const auto u = static_cast<float>(hit.point[ua]), v = static_cast<float>(hit.point[va]);
    cv::Vec3f c = synth_detail::EvalMaterial(data_->materials[data_->room_material[hit.face]], u, v,
                                             static_cast<float>(kRoom[ua]), static_cast<float>(kRoom[va]), fp);
    for (const auto& decal : data_->room_decals[hit.face]) synth_detail::PaintDecal(decal, u, v, fp, &c);
    return c;
  }
  const SceneBox& b = data_->boxes[hit.primitive];
  const int m = axis == 2 ? data_->top_material[hit.primitive] : data_->side_material[hit.primitive];
  // Box faces use coordinates from the box's corner, so equal boxes still look different (the
  // material seeds differ too) and patterns sized from the face (cabinet doors) line up with it.
  return synth_detail::EvalMaterial(
      data_->materials[m], static_cast<float>(hit.point[ua] - b.min[ua]), static_cast<float>(hit.point[va] - b.min[va]),
      static_cast<float>(b.max[ua] - b.min[ua]), static_cast<float>(b.max[va] - b.min[va]), fp);
}

float Scene::Shading(const Vec3& normal) const {
  // Half-Lambert: every face orientation gets a different brightness, none goes black.
  const double lambert = 0.5 + 0.5 * normal.dot(LightDirection());
  return static_cast<float>(0.35 + 0.65 * lambert);
}

cv::Vec3f Scene::Radiance(const SurfaceHit& hit, double footprint_m) const {
  return Albedo(hit, footprint_m) * Shading(hit.normal);
}

bool Scene::IsFree(const Vec3& p, double wall_margin_m, double box_margin_m) const {
  for (int a = 0; a < 3; ++a) {
    if (p[a] < wall_margin_m || p[a] > kRoom[a] - wall_margin_m) return false;
  }
  for (const SceneBox& b : data_->boxes) {
    const Vec3 outside = (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero());
    if (outside.norm() < box_margin_m) return false;
  }
  return true;
}

}  // namespace mmvo
