// Procedural surface textures of the synthetic scene (internal to src/synth).
//
// Every texture is a pure function of surface coordinates (u, v) in metres and a seed, so a surface
// point has the same colour from every view. `footprint_m` is the size of one pixel on the surface:
// detail finer than it is faded out and step edges are smoothed over it, so that distant surfaces
// do not alias into flickering speckle when the camera moves.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace mmvo::synth_detail {

using Color = cv::Vec3f;  // BGR in [0, 1]

// Integer hash of three words (a murmur-style finaliser): the source of all texture randomness.
inline uint32_t Hash(uint32_t a, uint32_t b, uint32_t c) {
  uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}
// Cheap one-word remix (Wellons' "lowbias32"), to derive further random numbers from a hash.
inline uint32_t Remix(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}
// Hash of an integer lattice point, cheaper than Hash() for the noise inner loops.
inline uint32_t LatticeHash(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = (x * 0x8DA6B343u) ^ (y * 0xD8163841u) ^ seed;
  h = (h ^ (h >> 13)) * 0x5BD1E995u;
  return h ^ (h >> 15);
}
inline float Unit(uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

// Colour from hue [0, 1), saturation and value (both [0, 1]).
Color Hsv(float hue, float saturation, float value);

enum class Pattern {
  kFlat,       // base colour with faint noise
  kPlaster,    // painted wall: noise, small and large marks
  kWallpaper,  // plaster plus vertical stripes of period `scale_m`
  kTiles,      // floor tiles of size `scale_m` with dark grout
  kCeiling,    // light panels of size `scale_m` with thin joints
  kWood,       // grain along u, knots
  kPainted,    // cabinet front: doors with grooves and handles sized from the face extent
  kBook,       // book spine: saturated colour, bands and a label with "text"
  kMetal,      // dark, slightly noisy
};

struct Material {
  Pattern pattern = Pattern::kFlat;
  Color base{0.7f, 0.7f, 0.7f};
  Color accent{0.3f, 0.3f, 0.3f};  // colour of large marks, stripes, labels
  float scale_m = 0.5f;            // pattern period where the pattern has one [m]
  uint32_t seed = 0;
};

// A flat shape drawn in face coordinates.
struct Shape {
  enum Kind { kRect, kDisc, kRing, kOutline, kChecker } kind = kRect;
  float cx = 0, cy = 0;        // centre [m]
  float hx = 0, hy = 0;        // half extents (kDisc/kRing: radius in hx) [m]
  float cos_a = 1, sin_a = 0;  // rotation
  float line_m = 0.01f;        // ring / outline line width, checker cell size [m]
  Color color{0, 0, 0};
  Color color2{1, 1, 1};  // second checker colour
};

// A rectangle painted on a wall, floor or ceiling: poster, door, window, light, baseboard.
struct Decal {
  float u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // extent in face coordinates [m]
  float frame_m = 0;                     // width of the frame along the border [m]
  Color frame_color{0.05f, 0.05f, 0.05f};
  Material fill;              // evaluated in decal-local coordinates
  std::vector<Shape> shapes;  // drawn over the fill, in face coordinates
};

// Albedo of a material at (u, v) on a face of size width_m × height_m.
Color EvalMaterial(const Material& m, float u, float v, float width_m, float height_m, float footprint_m);

// Paints the decal over *color when (u, v) lies on it; returns whether it did.
bool PaintDecal(const Decal& d, float u, float v, float footprint_m, Color* color);

// A framed picture of high-contrast shapes filling [u0, u0 + w] × [v0, v0 + h].
Decal MakePoster(float u0, float v0, float w, float h, uint32_t seed);

}  // namespace mmvo::synth_detail
