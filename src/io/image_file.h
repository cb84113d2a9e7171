// Internal: loading one colour or depth image for a sequence reader, with every failure turned into
// a message that names the file (the readers report it as kCorrupt, they never throw for it).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace mmvo {

constexpr long kDefaultMaxImagePixels = 40000000;  // DatasetOptions::max_image_pixels

// Reads `path` into a buffer and decodes it unchanged (bit depth and channels as stored).
// Returns "" on success, otherwise why it failed (missing, not a regular file, empty, truncated,
// undecodable, a header declaring more than `max_pixels` pixels: refused before decoding).
// PNG files are checked for a complete chunk stream ending in IEND and for the IHDR size, because
// libpng may hand back a partially decoded image for a file cut short.
std::string DecodeImageFile(const std::string& path, cv::Mat* image, long max_pixels = kDefaultMaxImagePixels);

// Colour image as CV_8UC3 BGR. 1-channel images are converted to BGR and `*converted_gray` is set
// (the caller warns); 4-channel images lose their alpha. Anything not 8-bit is an error.
std::string LoadColorImage(const std::string& path, cv::Mat* image, bool* converted_gray,
                           long max_pixels = kDefaultMaxImagePixels);

// Depth image, which must be CV_16UC1.
std::string LoadDepthImage(const std::string& path, cv::Mat* image, long max_pixels = kDefaultMaxImagePixels);

}  // namespace mmvo
