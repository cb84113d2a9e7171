// Options of the line stages: the `lsd` segment detector (section `features.lsd`) and the `lbd`
// segment descriptor (section `features.lbd`).
//
//   features:
//     line_detectors: [lsd]
//     line_descriptor: lbd
//     lsd: {variant: grow, max_lines: 150, min_length_px: 10}
//     lbd: {variant: bands, samples_along: 32}
//
// LSD variants (all return segments in full-resolution pixels, oriented as LSD orients them: the
// brighter side on the left of start -> end, image y pointing down):
//   faithful  OpenCV's cv::createLineSegmentDetector on the input image (the thesis's detector),
//             with `refine` std or none and LSD's own internal `scale`. ~25-30 ms per 640x480
//             frame on this platform.
//   half_res  The same detector at scale 0.5 (its Gaussian sub-sampling), ~10-14 ms.
//   grow      Our implementation of LSD's line-support regions (src/features/lsd_grow.h) on a
//             half-resolution image: the same growing, rectangle and density refinement, one
//             a-contrario test per region instead of LSD's iterative rectangle improvement;
//             ~2-3 ms. The default.
// The half-resolution variants move every kept segment onto the sub-pixel edge of the full
// resolution image (refine_full_res) and report the region width scaled to what `faithful`
// reports for the same edge (see lsd_detector.cc). The gradient and region parameters
// (gradient_quant, angle_tolerance_deg, density_threshold, log_eps) are LSD's and apply to every
// variant. Then segments shorter than min_length_px are dropped and, with max_lines > 0, only the
// longest max_lines are kept, sorted by decreasing length.
//
// LBD variants (256-bit binary Line Band Descriptor, 32 bytes, 9 bands of band_width_px rows):
//   opencv  cv::line_descriptor::BinaryDescriptor::compute at octave 0; ~8-10 ms for 150 lines.
//   bands   Our implementation of the same descriptor (src/features/lbd_bands.h) that sums each
//           band row over at most samples_along points of the segment; ~1 ms for 150 lines with
//           matching precision and recall within a few percent of `opencv`. The default.
// The two variants' bits are not interchangeable (different band-pair order).
#pragma once

#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

struct LsdOptions {
  std::string variant = "grow";       // grow | half_res | faithful
  std::string refine = "std";         // faithful only: OpenCV's LSD_REFINE_STD (std) or NONE (none)
  double scale = 0.8;                 // faithful only: LSD's internal image scale, (0, 1]
  double gradient_quant = 2.0;        // LSD's q: gradient threshold q / sin(angle tolerance) [grey levels]
  double angle_tolerance_deg = 22.5;  // level-line alignment tolerance [deg]
  double density_threshold = 0.7;     // region pixels / rectangle area, [0, 1)
  double log_eps = 0.0;               // detection threshold -log10(NFA) > log_eps (grow; faithful ignores it
                                      // with refine std/none, as OpenCV only tests the NFA in ADV mode)
  bool refine_full_res = true;        // half_res, grow: refine segments at full resolution
  double min_length_px = 10.0;        // shorter segments are dropped [px]
  int max_lines = 150;                // keep the longest segments; 0 keeps all

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (features.lsd.*)
};

struct LbdOptions {
  std::string variant = "bands";  // bands | opencv
  int band_width_px = 7;          // rows per band [px] (OpenCV's widthOfBand_)
  int samples_along = 32;         // bands only: samples per band row along the segment

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (features.lbd.*)
};

}  // namespace mmvo
