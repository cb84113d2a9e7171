// The furniture and decoration of the synthetic room. Geometry is fixed so that the trajectories
// (trajectory.cc) can be designed around it: everything stands along the walls and the middle of
// the room, x in [1.2, 4.8], y in [1.1, 3.6], is free. The seed picks colours, patterns, poster
// pictures and the books.
#include <cmath>

#include "synth/scene_data.h"

namespace mmvo::synth_detail {
namespace {

class RoomBuilder {
 public:
  RoomBuilder(uint32_t seed, Scene::Data* data) : seed_(seed), data_(data) {}

  float Rand() { return Unit(Hash(seed_, ++draws_, 0xB01Du)); }
  float Rand(float lo, float hi) { return lo + (hi - lo) * Rand(); }

  int AddMaterial(Pattern pattern, const Color& base, const Color& accent, float scale_m = 0.5f) {
    Material m;
    m.pattern = pattern;
    m.base = base;
    m.accent = accent;
    m.scale_m = scale_m;
    m.seed = Hash(seed_, static_cast<uint32_t>(data_->materials.size()), 0x3A7u);
    data_->materials.push_back(m);
    return static_cast<int>(data_->materials.size()) - 1;
  }
  const Material& material(int i) const { return data_->materials[i]; }

  void AddBox(const Vec3& min, const Vec3& max, int side, int top = -1) {
    data_->boxes.push_back({min, max});
    data_->side_material.push_back(side);
    data_->top_material.push_back(top < 0 ? side : top);
  }
  void AddDecal(int face, const Decal& d) { data_->room_decals[face].push_back(d); }

  // Several draws for one call are made one statement each, so that a seed gives the same scene
  // with every compiler (the order of a call's arguments is unspecified in C++). The order is the
  // one GCC gave the argument lists the scenes were first made with: the last argument first.
  Color RandHsv(float h0, float h1, float s0, float s1, float v0, float v1) {
    const float v = Rand(v0, v1);
    const float s = Rand(s0, s1);
    const float h = Rand(h0, h1);
    return Hsv(h, s, v);
  }
  Color WoodColor() { return RandHsv(0.05f, 0.1f, 0.45f, 0.7f, 0.4f, 0.62f); }
  // Rand(0, 1) is exactly Rand() (0 + 1 * r): any hue.
  Color PaintColor() { return RandHsv(0.0f, 1.0f, 0.25f, 0.6f, 0.5f, 0.85f); }
  Color Accent() { return RandHsv(0.0f, 1.0f, 0.45f, 0.8f, 0.3f, 0.65f); }
  // A material of a random colour and a random accent (the accent drawn first, as above).
  int Wood(Pattern pattern) {
    const Color accent = Accent();
    return AddMaterial(pattern, WoodColor(), accent);
  }
  int Paint(Pattern pattern) {
    const Color accent = Accent();
    return AddMaterial(pattern, PaintColor(), accent);
  }

  void Build();

 private:
  void Shell();
  void Shelf();
  void TableAndChair();
  void Cabinets();
  void DoorAndWindow();
  void Posters();

  uint32_t seed_;
  Scene::Data* data_;
  uint32_t draws_ = 0;
};

void RoomBuilder::Shell() {
  const float hue = Rand();
  const int wallpaper_wall = static_cast<int>(Rand() * 4);
  for (int face = 0; face < 4; ++face) {
    const float v = Rand(0.7f, 0.85f);
    const float sat = Rand(0.1f, 0.3f);
    const Color base = Hsv(hue + Rand(-0.08f, 0.08f), sat, v);
    const bool paper = face == wallpaper_wall;
    const float scale = Rand(0.1f, 0.2f);
    const Color accent = Accent();
    data_->room_material[face] = AddMaterial(paper ? Pattern::kWallpaper : Pattern::kPlaster, base, accent, scale);
    const float length = face < 2 ? Scene::kRoomY : Scene::kRoomX;
    // Baseboard and, on the papered wall, a rail: long straight edges along every wall.
    Decal board;
    board.u0 = 0.0f;
    board.u1 = length;
    board.v0 = 0.0f;
    board.v1 = 0.08f;
    board.frame_m = 0.006f;
    const Color board_accent = Accent();
    board.fill = material(AddMaterial(Pattern::kWood, WoodColor() * 0.7f, board_accent));
    AddDecal(face, board);
    if (paper) {
      Decal rail = board;
      rail.v0 = 0.88f;
      rail.v1 = 0.93f;
      AddDecal(face, rail);
    }
  }
  data_->room_material[4] = [&] {
    const float scale = Rand(0.4f, 0.6f);
    const Color accent = Accent();
    return AddMaterial(Pattern::kTiles, RandHsv(0.04f, 0.14f, 0.15f, 0.35f, 0.5f, 0.65f), accent, scale);
  }();
  const Color ceiling_accent = Accent();
  data_->room_material[5] =
      AddMaterial(Pattern::kCeiling, Color(0.86f, 0.87f, 0.88f) * Rand(0.93f, 1.0f), ceiling_accent, 0.6f);
  for (float x0 : {1.8f, 3.6f}) {
    Decal light;
    light.u0 = x0;
    light.u1 = x0 + 0.6f;
    light.v0 = 1.6f;
    light.v1 = 3.2f;
    light.frame_m = 0.03f;
    light.frame_color = Color(0.55f, 0.55f, 0.58f);
    light.fill = material(AddMaterial(Pattern::kFlat, Color(0.97f, 0.97f, 0.96f), Accent()));
    AddDecal(5, light);
  }
  Decal rug;
  rug.u0 = 2.0f;
  rug.u1 = 4.0f;
  rug.v0 = 1.7f;
  rug.v1 = 3.0f;
  rug.frame_m = 0.07f;
  rug.frame_color = Accent();
  const float rug_scale = Rand(0.08f, 0.16f);
  const Color rug_accent = Accent();
  rug.fill = material(AddMaterial(Pattern::kWallpaper, PaintColor(), rug_accent, rug_scale));
  AddDecal(4, rug);
}

void RoomBuilder::Shelf() {
  const int wood = Wood(Pattern::kWood);
  const double y0 = 1.0, y1 = 2.2, depth = 0.35, height = 2.0;
  AddBox({0, y0, 0}, {0.012, y1, height}, wood);
  AddBox({0, y0, 0}, {depth, y0 + 0.02, height}, wood);
  AddBox({0, y1 - 0.02, 0}, {depth, y1, height}, wood);
  AddBox({0, y0 + 0.02, 0}, {depth, y1 - 0.02, 0.06}, wood);
  for (double z : {0.42, 0.82, 1.22, 1.62, 1.98}) AddBox({0.012, y0 + 0.02, z}, {depth, y1 - 0.02, z + 0.02}, wood);
  for (double base : {0.06, 0.44, 0.84, 1.24}) {
    double y = y0 + 0.025;
    while (true) {
      if (Rand() < 0.12f) y += Rand(0.03f, 0.12f);
      const double w = Rand(0.018f, 0.05f);
      if (y + w > y1 - 0.025) break;
      const double h = Rand(0.18f, 0.33f), d = Rand(0.16f, 0.27f);
      const int book = [&] {
        const Color accent = Rand() < 0.5f ? Color(0.2f, 0.75f, 0.85f) : Color(0.08f, 0.08f, 0.08f);
        return AddMaterial(Pattern::kBook, RandHsv(0.0f, 1.0f, 0.55f, 0.9f, 0.3f, 0.85f), accent);
      }();
      AddBox({depth - 0.02 - d, y, base}, {depth - 0.02, y + w, base + h}, book);
      y += w + 0.002;
    }
  }
  double y = y0 + 0.05;
  for (int i = 0; i < 3; ++i) {
    const double w = Rand(0.25f, 0.33f);
    // The material before the height, in two statements (see RandHsv).
    const int paint = Paint(Pattern::kPainted);
    const double top = 1.64 + Rand(0.15f, 0.3f);
    AddBox({0.05, y, 1.64}, {0.32, y + w, top}, paint);
    y += w + 0.05;
  }
}

void RoomBuilder::TableAndChair() {
  const int wood = Wood(Pattern::kWood);
  const int metal = AddMaterial(Pattern::kMetal, Color(0.2f, 0.2f, 0.22f), Accent());
  AddBox({3.6, 3.9, 0.71}, {5.0, 4.7, 0.75}, wood);
  for (double x : {3.63, 4.92}) {
    for (double y : {3.93, 4.62}) AddBox({x, y, 0}, {x + 0.05, y + 0.05, 0.71}, metal);
  }
  const int cover = AddMaterial(Pattern::kBook, Hsv(Rand(), 0.7f, 0.6f), Color(0.9f, 0.8f, 0.2f));
  AddBox({3.8, 4.2, 0.75}, {4.1, 4.45, 0.79}, cover);
  AddBox({3.82, 4.22, 0.79}, {4.07, 4.42, 0.82}, Paint(Pattern::kBook));
  AddBox({4.5, 4.3, 0.75}, {4.8, 4.6, 0.95}, Paint(Pattern::kPainted));
  const int seat = Wood(Pattern::kWood);
  AddBox({5.05, 4.05, 0.43}, {5.5, 4.5, 0.47}, seat);
  AddBox({5.46, 4.05, 0.47}, {5.5, 4.5, 0.95}, seat);
  for (double x : {5.06, 5.46}) {
    for (double y : {4.06, 4.46}) AddBox({x, y, 0}, {x + 0.035, y + 0.035, 0.43}, metal);
  }
}

void RoomBuilder::Cabinets() {
  const int top = Wood(Pattern::kWood);
  AddBox({1.5, 0, 0}, {2.5, 0.5, 0.9}, Paint(Pattern::kPainted), top);
  AddBox({1.7, 0.1, 0.9}, {2.0, 0.35, 1.15}, Paint(Pattern::kPainted));
  AddBox({2.1, 0.08, 0.9}, {2.4, 0.3, 0.96}, Paint(Pattern::kBook));
  AddBox({4.2, 0, 0}, {5.6, 0.45, 0.8}, Paint(Pattern::kPainted), top);
  AddBox({5.2, 0.15, 0.8}, {5.35, 0.3, 1.2}, AddMaterial(Pattern::kMetal, Color(0.3f, 0.3f, 0.32f), Accent()));
  AddBox({5.45, 1.5, 0}, {6.0, 2.7, 2.1}, Paint(Pattern::kPainted), top);
  AddBox({5.55, 1.7, 2.1}, {5.9, 2.3, 2.35}, Paint(Pattern::kPainted));
}

void RoomBuilder::DoorAndWindow() {
  Decal door;
  door.u0 = 1.0f;
  door.u1 = 1.9f;
  door.v0 = 0.0f;
  door.v1 = 2.05f;
  door.fill = material(Wood(Pattern::kWood));
  for (float vc : {0.55f, 1.45f}) {
    Shape panel;
    panel.kind = Shape::kOutline;
    panel.cx = 1.45f;
    panel.cy = vc;
    panel.hx = 0.3f;
    panel.hy = 0.36f;
    panel.line_m = 0.012f;
    panel.color = door.fill.base * 0.45f;
    door.shapes.push_back(panel);
  }
  AddDecal(3, door);
  const int trim = AddMaterial(Pattern::kFlat, Color(0.9f, 0.9f, 0.88f), Accent());
  AddBox({0.93, 4.975, 0}, {1.0, 5.0, 2.12}, trim);
  AddBox({1.9, 4.975, 0}, {1.97, 5.0, 2.12}, trim);
  AddBox({0.93, 4.975, 2.05}, {1.97, 5.0, 2.12}, trim);
  AddBox({1.76, 4.95, 0.98}, {1.86, 5.0, 1.02}, AddMaterial(Pattern::kMetal, Color(0.7f, 0.7f, 0.7f), Accent()));

  Decal window;
  window.u0 = 3.0f;
  window.u1 = 4.4f;
  window.v0 = 0.95f;
  window.v1 = 2.2f;
  window.frame_m = 0.05f;
  window.frame_color = Color(0.92f, 0.92f, 0.92f);
  window.fill = material(AddMaterial(Pattern::kFlat, Hsv(0.58f, 0.3f, 0.92f), Accent()));
  for (int i = 0; i < 4; ++i) {  // roofs across the street
    Shape building;
    building.hx = Rand(0.08f, 0.2f);
    building.hy = Rand(0.1f, 0.3f);
    building.cx = Rand(3.1f, 4.3f);
    building.cy = 0.95f + building.hy;
    building.color = RandHsv(0.0f, 0.1f, 0.1f, 0.4f, 0.35f, 0.6f);
    window.shapes.push_back(building);
  }
  Shape bar;
  bar.cx = 3.7f;
  bar.cy = 1.575f;
  bar.hx = 0.025f;
  bar.hy = 0.63f;
  bar.color = window.frame_color;
  window.shapes.push_back(bar);
  bar.hx = 0.7f;
  bar.hy = 0.02f;
  bar.cy = 1.75f;
  window.shapes.push_back(bar);
  AddDecal(1, window);
  AddBox({5.85, 2.95, 0.9}, {6.0, 4.45, 0.95}, trim);
  AddBox({5.9, 3.1, 0.15}, {5.97, 4.3, 0.75},
         AddMaterial(Pattern::kWallpaper, Color(0.85f, 0.85f, 0.83f), Color(0.5f, 0.5f, 0.5f), 0.05f));
}

void RoomBuilder::Posters() {
  struct Slot {
    int face;
    float u0, u1, v0, v1;
  };
  const Slot slots[] = {{0, 2.5f, 3.5f, 1.0f, 2.2f}, {0, 3.7f, 4.7f, 0.9f, 2.1f}, {1, 0.3f, 1.3f, 1.0f, 2.1f},
                        {2, 0.2f, 1.3f, 1.0f, 2.2f}, {2, 1.6f, 2.5f, 1.2f, 2.3f}, {2, 2.8f, 3.9f, 0.9f, 2.2f},
                        {2, 4.3f, 5.5f, 1.1f, 2.2f}, {3, 0.1f, 0.8f, 1.0f, 1.9f}, {3, 2.2f, 3.4f, 0.9f, 2.2f},
                        {3, 3.8f, 5.6f, 1.1f, 2.3f}};
  uint32_t i = 0;
  for (const Slot& s : slots) {
    const float w = (s.u1 - s.u0) * Rand(0.6f, 0.95f), h = (s.v1 - s.v0) * Rand(0.6f, 0.95f);
    const float u0 = s.u0 + Rand() * (s.u1 - s.u0 - w), v0 = s.v0 + Rand() * (s.v1 - s.v0 - h);
    AddDecal(s.face, MakePoster(u0, v0, w, h, Hash(seed_, ++i, 0x905u)));
  }
}

void RoomBuilder::Build() {
  Shell();
  Shelf();
  TableAndChair();
  Cabinets();
  DoorAndWindow();
  Posters();
}

}  // namespace

void BuildRoom(uint32_t seed, Scene::Data* data) { RoomBuilder(seed, data).Build(); }

}  // namespace mmvo::synth_detail
