#include "synth/texture.h"

#include <algorithm>
#include <cmath>

namespace mmvo::synth_detail {
namespace {

// floor() for texture coordinates: std::floor is a library call on baseline x86-64 (no SSE4.1),
// and textures call it several times per pixel.
inline float FastFloor(float x) {
  const float i = static_cast<float>(static_cast<int32_t>(x));
  return x < i ? i - 1.0f : i;
}

inline float Clamp01(float x) { return std::min(1.0f, std::max(0.0f, x)); }
inline Color Mix(const Color& a, const Color& b, float t) { return a + (b - a) * t; }
inline float Frac(float x) { return x - FastFloor(x); }

// Fraction of a pixel of size `fp` covered by the inside (sd < 0) of a signed-distance shape.
inline float Coverage(float sd, float fp) { return Clamp01(0.5f - sd / fp); }

// How visible a periodic detail of the given period is at this footprint: 1 when a period spans
// at least 4 pixels, 0 below 2 (where it would alias).
inline float DetailFade(float period_m, float fp) { return Clamp01(0.5f * (period_m / fp - 2.0f)); }

inline float SdBox(float px, float py, float hx, float hy) {
  const float dx = std::fabs(px) - hx, dy = std::fabs(py) - hy;
  const float ox = std::max(dx, 0.0f), oy = std::max(dy, 0.0f);
  return std::sqrt(ox * ox + oy * oy) + std::min(std::max(dx, dy), 0.0f);
}

float ValueNoise(float x, float y, uint32_t seed) {
  const float fx = FastFloor(x), fy = FastFloor(y);
  const auto ix = static_cast<uint32_t>(static_cast<int32_t>(fx));
  const auto iy = static_cast<uint32_t>(static_cast<int32_t>(fy));
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = Unit(LatticeHash(ix, iy, seed)), b = Unit(LatticeHash(ix + 1, iy, seed));
  const float c = Unit(LatticeHash(ix, iy + 1, seed)), d = Unit(LatticeHash(ix + 1, iy + 1, seed));
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Fractal value noise in about [-1, 1]: octaves double in frequency from `freq` (1/m); those too
// fine for the footprint fade out (so distant surfaces get flatter, as a camera would average
// them).
float Fbm(float u, float v, float freq, int octaves, float fp, uint32_t seed) {
  float sum = 0.0f, amp = 0.5f, norm = 0.0f;
  for (int k = 0; k < octaves; ++k) {
    const float fade = DetailFade(1.0f / freq, fp);
    norm += amp;
    if (fade <= 0.0f) break;
    // Offsets per octave keep lattice points of different octaves from lining up.
    sum += amp * fade * (ValueNoise(u * freq + 17.3f * k, v * freq - 9.1f * k, seed + k) - 0.5f);
    freq *= 2.0f;
    amp *= 0.6f;
  }
  return 2.0f * sum / norm;
}

struct Mark {
  float coverage = 0.0f;
  float tone = 0.0f;  // [0, 1), picks the mark's colour
};

// One random shape (rotated rectangle, disc or ring) in each cell of a grid with probability
// `density`, kept inside its cell so that only that cell needs looking at. These give the corners
// and blobs point detectors need; the sizes are chosen per surface to span 1-10 cm.
Mark Marks(float u, float v, float cell, float density, float fp, uint32_t seed) {
  static const float kCos[8] = {1.0f, 0.9239f, 0.7071f, 0.3827f, 0.0f, -0.3827f, -0.7071f, -0.9239f};
  static const float kSin[8] = {0.0f, 0.3827f, 0.7071f, 0.9239f, 1.0f, 0.9239f, 0.7071f, 0.3827f};
  const float gx = FastFloor(u / cell), gy = FastFloor(v / cell);
  const uint32_t h = LatticeHash(static_cast<uint32_t>(static_cast<int32_t>(gx)),
                                 static_cast<uint32_t>(static_cast<int32_t>(gy)), seed);
  if (Unit(h) >= density) return {};
  const uint32_t h1 = Remix(h), h2 = Remix(h1), h3 = Remix(h2);
  const float radius = (0.14f + 0.3f * Unit(h1)) * cell;  // bounding radius
  const float slack = 0.5f * cell - radius;
  const float cx = (gx + 0.5f) * cell + (2.0f * Unit(h2) - 1.0f) * slack;
  const float cy = (gy + 0.5f) * cell + (2.0f * Unit(h3) - 1.0f) * slack;
  const float px = u - cx, py = v - cy;
  float sd = 0.0f, area = 0.0f;
  switch ((h1 >> 3) % 5) {
    case 0:
    case 1:
    case 2: {
      const int a = static_cast<int>((h2 >> 5) % 8);
      const float qx = kCos[a] * px + kSin[a] * py, qy = -kSin[a] * px + kCos[a] * py;
      const float aspect = 0.3f + 0.7f * Unit(h3 * 7u + 1u);
      const float hx = radius / std::sqrt(1.0f + aspect * aspect);
      sd = SdBox(qx, qy, hx, aspect * hx);
      area = 4.0f * aspect * hx * hx;
      break;
    }
    case 3:
      sd = std::sqrt(px * px + py * py) - 0.8f * radius;
      area = 2.0f * radius * radius;
      break;
    default:
      sd = std::fabs(std::sqrt(px * px + py * py) - 0.65f * radius) - 0.2f * radius;
      area = 1.6f * radius * radius;
      break;
  }
  // A mark smaller than the footprint covers at most its area's share of the pixel; without this
  // the smoothed edge would make tiny marks grow into large grey blobs at a distance.
  return {Coverage(sd, fp) * std::min(1.0f, area / (fp * fp)), Unit(Remix(h3))};
}

// Antialiased thin lines on a square grid of the given period: coverage of the line.
float GridLines(float u, float v, float period, float half_width, float fp) {
  const float fu = Frac(u / period), fv = Frac(v / period);
  const float d = std::min(std::min(fu, 1.0f - fu), std::min(fv, 1.0f - fv)) * period;
  const float fade = DetailFade(period, fp);
  return fade * Coverage(d - half_width, fp) + (1.0f - fade) * (4.0f * half_width / period);
}

Color DarkOrLight(const Color& c, float tone) {
  if (tone < 0.55f) return c * (0.3f + 0.25f * tone);
  const Color light = c * 1.35f + Color(0.15f, 0.15f, 0.15f);
  return {std::min(light[0], 1.0f), std::min(light[1], 1.0f), std::min(light[2], 1.0f)};
}

Color Plaster(const Material& m, float u, float v, float fp, bool stripes) {
  const float n = Fbm(u, v, 1.0f, 3, fp, m.seed);
  Color c = m.base * (1.0f + 0.2f * n);
  if (stripes) {
    const float p = m.scale_m;
    const float sd = std::fabs(Frac(u / p) - 0.5f) * p - 0.2f * p;
    const float fade = DetailFade(p, fp);
    c = Mix(c, m.accent * (1.0f + 0.2f * n), 0.55f * (fade * Coverage(sd, fp) + (1 - fade) * 0.4f));
  }
  const Mark big = Marks(u, v, 0.32f, 0.45f, fp, m.seed + 11);
  if (big.coverage > 0) c = Mix(c, big.tone < 0.5f ? m.accent : DarkOrLight(m.accent, big.tone), 0.85f * big.coverage);
  const Mark small = Marks(u, v, 0.075f, 0.6f, fp, m.seed + 23);
  if (small.coverage > 0) c = Mix(c, DarkOrLight(c, small.tone), 0.9f * small.coverage);
  return c;
}

Color Tiles(const Material& m, float u, float v, float fp) {
  const float t = m.scale_m;
  const uint32_t h = Hash(static_cast<uint32_t>(static_cast<int32_t>(FastFloor(u / t))),
                          static_cast<uint32_t>(static_cast<int32_t>(FastFloor(v / t))), m.seed);
  const float shade = 0.8f + 0.4f * Unit(h);
  Color c = Mix(m.base, m.accent, 0.35f * Unit(Hash(h, 9, m.seed))) * shade;
  c *= 1.0f + 0.15f * Fbm(u, v, 1.5f, 3, fp, m.seed);
  const Mark small = Marks(u, v, 0.06f, 0.5f, fp, m.seed + 5);
  if (small.coverage > 0) c = Mix(c, DarkOrLight(c, small.tone), 0.8f * small.coverage);
  return Mix(c, m.base * 0.25f, GridLines(u, v, t, 0.004f, fp));
}

Color Ceiling(const Material& m, float u, float v, float fp) {
  Color c = m.base * (1.0f + 0.1f * Fbm(u, v, 1.0f, 3, fp, m.seed));
  const Mark small = Marks(u, v, 0.09f, 0.4f, fp, m.seed + 3);
  if (small.coverage > 0) c = Mix(c, DarkOrLight(c, small.tone), 0.7f * small.coverage);
  return Mix(c, m.base * 0.6f, GridLines(u, v, m.scale_m, 0.003f, fp));
}

Color Wood(const Material& m, float u, float v, float fp) {
  const float period = 0.045f;
  const float s = v / period + 1.8f * ValueNoise(u * 1.3f, v * 4.0f, m.seed);
  const float line = 1.0f - std::fabs(Frac(s) - 0.5f) * 2.0f;  // 1 at the grain line
  const float fade = DetailFade(period, fp);
  const float grain = fade * line * line * line + (1.0f - fade) * 0.25f;
  Color c = m.base * (1.0f + 0.15f * Fbm(u, v, 2.0f, 3, fp, m.seed + 1)) * (1.0f - 0.3f * grain);
  const Mark knot = Marks(u, v, 0.22f, 0.3f, fp, m.seed + 7);
  if (knot.coverage > 0) c = Mix(c, m.base * 0.4f, knot.coverage);
  const Mark small = Marks(u, v, 0.05f, 0.35f, fp, m.seed + 13);
  if (small.coverage > 0) c = Mix(c, DarkOrLight(c, small.tone), 0.6f * small.coverage);
  return c;
}

// Cabinet fronts: the face splits into doors about 0.5 m wide, each with an inset groove and a
// handle near the side where it meets its neighbour.
Color Painted(const Material& m, float u, float v, float w, float h, float fp) {
  Color c = m.base * (1.0f + 0.12f * Fbm(u, v, 1.0f, 3, fp, m.seed));
  const Mark sticker = Marks(u, v, 0.14f, 0.3f, fp, m.seed + 17);
  if (sticker.coverage > 0) c = Mix(c, DarkOrLight(m.accent, sticker.tone), sticker.coverage);
  const int doors = std::max(1, static_cast<int>(std::lround(w / 0.5f)));
  const float dw = w / doors;
  const int i = std::min(doors - 1, std::max(0, static_cast<int>(u / dw)));
  const float du = u - i * dw;
  const float gap = std::min(du, dw - du) - 0.002f;
  const float inset = 0.04f;
  const float groove = std::fabs(SdBox(du - 0.5f * dw, v - 0.5f * h, 0.5f * dw - inset, 0.5f * h - inset)) - 0.003f;
  const Color dark = m.base * 0.3f;
  c = Mix(c, dark, Coverage(std::min(gap, groove), fp));
  const bool right = doors == 1 || i % 2 == 0;
  const float hx = right ? dw - 0.065f : 0.065f;
  const float handle = SdBox(du - hx, v - 0.72f * h, 0.007f, std::min(0.06f, 0.15f * h));
  return Mix(c, Color(0.12f, 0.12f, 0.13f), Coverage(handle, fp));
}

Color Book(const Material& m, float u, float v, float w, float h, float fp) {
  Color c = m.base * (1.0f + 0.1f * Fbm(u, v, 3.0f, 3, fp, m.seed));
  const float band = std::min(std::fabs(v - 0.08f * h), std::fabs(v - 0.92f * h)) - 0.004f;
  c = Mix(c, m.accent, Coverage(band, fp));
  const float label = SdBox(u - 0.5f * w, v - 0.62f * h, 0.5f * w - 0.004f, 0.09f * h);
  const float cov = Coverage(label, fp);
  if (cov > 0) {
    Color paper(0.85f, 0.9f, 0.92f);
    const Mark text = Marks(u, v, 0.01f, 0.75f, fp, m.seed + 2);
    paper = Mix(paper, Color(0.1f, 0.1f, 0.1f), text.coverage);
    c = Mix(c, paper, cov);
  }
  return c;
}

float ShapeDistance(const Shape& s, float u, float v) {
  const float px = u - s.cx, py = v - s.cy;
  const float qx = s.cos_a * px + s.sin_a * py, qy = -s.sin_a * px + s.cos_a * py;
  switch (s.kind) {
    case Shape::kDisc:
      return std::sqrt(px * px + py * py) - s.hx;
    case Shape::kRing:
      return std::fabs(std::sqrt(px * px + py * py) - s.hx) - 0.5f * s.line_m;
    case Shape::kOutline:
      return std::fabs(SdBox(qx, qy, s.hx, s.hy)) - 0.5f * s.line_m;
    default:
      return SdBox(qx, qy, s.hx, s.hy);
  }
}

// Antialiased checkerboard value in [0, 1] (0.5 when the cells are below the footprint).
float Checker(const Shape& s, float u, float v, float fp) {
  const float qx = s.cos_a * (u - s.cx) + s.sin_a * (v - s.cy);
  const float qy = -s.sin_a * (u - s.cx) + s.cos_a * (v - s.cy);
  auto square = [&](float x) {
    const float cell = FastFloor(x / s.line_m);
    const float f = x / s.line_m - cell;
    const float d = std::min(f, 1.0f - f) * s.line_m;
    const float sign = (static_cast<int64_t>(cell) & 1) ? -1.0f : 1.0f;
    return sign * Clamp01(2.0f * d / fp);
  };
  return 0.5f + 0.5f * square(qx) * square(qy);
}

}  // namespace

Color Hsv(float hue, float saturation, float value) {
  const float h = Frac(hue) * 6.0f;
  const int sector = static_cast<int>(h);
  const float f = h - sector;
  const float p = value * (1 - saturation), q = value * (1 - saturation * f), t = value * (1 - saturation * (1 - f));
  float r = value, g = t, b = p;
  switch (sector) {
    case 1:
      r = q;
      g = value;
      b = p;
      break;
    case 2:
      r = p;
      g = value;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = value;
      break;
    case 4:
      r = t;
      g = p;
      b = value;
      break;
    case 5:
      r = value;
      g = p;
      b = q;
      break;
    default:
      break;
  }
  return {b, g, r};
}

Color EvalMaterial(const Material& m, float u, float v, float width_m, float height_m, float footprint_m) {
  const float fp = std::max(footprint_m, 1e-4f);
  Color c;
  switch (m.pattern) {
    case Pattern::kPlaster:
      c = Plaster(m, u, v, fp, false);
      break;
    case Pattern::kWallpaper:
      c = Plaster(m, u, v, fp, true);
      break;
    case Pattern::kTiles:
      c = Tiles(m, u, v, fp);
      break;
    case Pattern::kCeiling:
      c = Ceiling(m, u, v, fp);
      break;
    case Pattern::kWood:
      c = Wood(m, u, v, fp);
      break;
    case Pattern::kPainted:
      c = Painted(m, u, v, width_m, height_m, fp);
      break;
    case Pattern::kBook:
      c = Book(m, u, v, width_m, height_m, fp);
      break;
    case Pattern::kMetal:
      c = m.base * (1.0f + 0.25f * Fbm(u, v, 4.0f, 3, fp, m.seed));
      break;
    default:
      c = m.base * (1.0f + 0.08f * Fbm(u, v, 1.5f, 2, fp, m.seed));
      break;
  }
  return {Clamp01(c[0]), Clamp01(c[1]), Clamp01(c[2])};
}

bool PaintDecal(const Decal& d, float u, float v, float footprint_m, Color* color) {
  const float fp = std::max(footprint_m, 1e-4f);
  if (u < d.u0 - fp || u > d.u1 + fp || v < d.v0 - fp || v > d.v1 + fp) return false;
  const float hw = 0.5f * (d.u1 - d.u0), hh = 0.5f * (d.v1 - d.v0);
  const float lu = u - d.u0, lv = v - d.v0;
  const float outer = Coverage(SdBox(lu - hw, lv - hh, hw, hh), fp);
  if (outer <= 0.0f) return false;
  Color fill = EvalMaterial(d.fill, lu, lv, 2 * hw, 2 * hh, fp);
  for (const Shape& s : d.shapes) {
    const float cov = Coverage(ShapeDistance(s, u, v), fp);
    if (cov <= 0.0f) continue;
    const Color sc = s.kind == Shape::kChecker ? Mix(s.color, s.color2, Checker(s, u, v, fp)) : s.color;
    fill = Mix(fill, sc, cov);
  }
  if (d.frame_m > 0.0f) {
    const float inner = SdBox(lu - hw, lv - hh, hw - d.frame_m, hh - d.frame_m);
    fill = Mix(fill, d.frame_color, Coverage(-inner, fp));
  }
  *color = Mix(*color, fill, outer);
  return true;
}

Decal MakePoster(float u0, float v0, float w, float h, uint32_t seed) {
  Decal d;
  d.u0 = u0;
  d.v0 = v0;
  d.u1 = u0 + w;
  d.v1 = v0 + h;
  uint32_t k = 0;
  auto next = [&]() { return Unit(Hash(seed, ++k, 0x9057E5u)); };
  d.frame_m = 0.015f + 0.02f * next();
  const float fv = next();
  d.frame_color = fv < 0.7f ? Color(0.05f, 0.05f, 0.06f) : Hsv(next(), 0.5f, 0.35f);
  const bool light_bg = next() < 0.6f;
  d.fill.pattern = Pattern::kFlat;
  // Every colour draws its value, then saturation, then hue, each in its own statement: C++ leaves
  // the order of a call's arguments open, and these are the draws GCC's right-to-left order gave
  // the scenes when they were made (clang, left to right, painted other posters).
  auto hsv = [&](float s0, float s1, float v0, float v1) {
    const float v = v0 + v1 * next();
    const float s = s0 + s1 * next();
    const float hue = next();
    return Hsv(hue, s, v);
  };
  d.fill.base = light_bg ? hsv(0.0f, 0.15f, 0.85f, 0.1f) : hsv(0.0f, 0.6f, 0.12f, 0.1f);
  d.fill.seed = Hash(seed, 77, 1);
  const int n = 6 + static_cast<int>(next() * 6);
  const float m = d.frame_m + 0.02f;
  const float side = std::min(w, h);
  for (int i = 0; i < n; ++i) {
    Shape s;
    const float kind = next();
    s.kind = kind < 0.35f   ? Shape::kRect
             : kind < 0.55f ? Shape::kDisc
             : kind < 0.7f  ? Shape::kRing
             : kind < 0.85f ? Shape::kOutline
                            : Shape::kChecker;
    s.hx = (0.05f + 0.15f * next()) * side;
    s.hy = (0.05f + 0.15f * next()) * side;
    if (s.kind == Shape::kDisc || s.kind == Shape::kRing) s.hy = s.hx;
    const float reach = std::max(s.hx, s.hy);
    s.cx = u0 + m + reach + next() * std::max(0.0f, w - 2 * (m + reach));
    s.cy = v0 + m + reach + next() * std::max(0.0f, h - 2 * (m + reach));
    const float angle = next() < 0.5f ? 0.0f : next() * 3.14159f;
    s.cos_a = std::cos(angle);
    s.sin_a = std::sin(angle);
    s.line_m = s.kind == Shape::kChecker ? reach / (2.0f + 2.0f * next()) : 0.008f + 0.02f * next();
    s.color = light_bg ? hsv(0.7f, 0.3f, 0.25f, 0.5f) : hsv(0.7f, 0.3f, 0.65f, 0.35f);
    s.color2 = s.kind == Shape::kChecker ? Color(0.92f, 0.92f, 0.9f) : s.color;
    if (s.kind == Shape::kChecker) s.color = Color(0.06f, 0.06f, 0.06f);
    d.shapes.push_back(s);
  }
  return d;
}

}  // namespace mmvo::synth_detail
