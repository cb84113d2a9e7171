#include "io/image_file.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmvo/core/file_paths.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

uint32_t BigEndian32(const unsigned char* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

struct PngHeader {
  int width = 0;
  int height = 0;
};

// Walks the chunk stream (length, type, data, CRC) up to IEND. A file cut anywhere either ends
// inside a chunk or before IEND, so this catches truncation that libpng might decode partially.
std::string CheckPngStructure(const std::vector<unsigned char>& buf, PngHeader* header) {
  const size_t n = buf.size();
  if (n < 8 + 25) return "is truncated (" + std::to_string(n) + " bytes, too short for a PNG header)";
  size_t pos = 8;
  bool first = true;
  while (pos + 12 <= n) {
    const uint32_t length = BigEndian32(&buf[pos]);
    const std::string type(reinterpret_cast<const char*>(&buf[pos + 4]), 4);
    if (length > 0x7FFFFFFFu) return "is corrupt (PNG chunk length out of range at byte " + std::to_string(pos) + ")";
    if (first) {
      if (type != "IHDR" || length != 13) return "is corrupt (PNG does not start with an IHDR chunk)";
      header->width = static_cast<int>(BigEndian32(&buf[pos + 8]));
      header->height = static_cast<int>(BigEndian32(&buf[pos + 12]));
      first = false;
    }
    const size_t end = pos + 12 + static_cast<size_t>(length);
    if (end > n) break;
    if (type == "IEND") return "";
    pos = end;
  }
  return "is truncated (" + std::to_string(n) + " bytes, PNG chunk stream ends before IEND)";
}

// JPEG has no chunk lengths to walk; a complete file ends with the EOI marker (some writers pad it).
bool JpegHasEnd(const std::vector<unsigned char>& buf) {
  const size_t n = buf.size();
  const size_t from = n > 64 ? n - 64 : 0;
  for (size_t i = n; i-- > from + 1;) {
    if (buf[i - 1] == 0xFF && buf[i] == 0xD9) return true;
  }
  return false;
}

// The frame size of a JPEG: its first start-of-frame segment (SOF0..SOF15 but DHT, JPG, DAC).
bool JpegSize(const std::vector<unsigned char>& buf, long* width, long* height) {
  size_t pos = 2;
  while (pos + 9 < buf.size()) {
    if (buf[pos] != 0xFF) return false;
    const unsigned char marker = buf[pos + 1];
    if (marker == 0xFF) {
      ++pos;  // fill byte
      continue;
    }
    const size_t length = (size_t{buf[pos + 2]} << 8) | buf[pos + 3];
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      *height = (long{buf[pos + 5]} << 8) | buf[pos + 6];
      *width = (long{buf[pos + 7]} << 8) | buf[pos + 8];
      return true;
    }
    if (marker == 0xDA || length < 2) return false;  // scan data: no frame header before it
    pos += 2 + length;
  }
  return false;
}

std::string TooLarge(long width, long height, long max_pixels) {
  if (width <= 0 || height <= 0 || static_cast<double>(width) * height <= static_cast<double>(max_pixels)) return "";
  return "declares " + std::to_string(width) + "x" + std::to_string(height) +
         " pixels, more than dataset.max_image_pixels (" + std::to_string(max_pixels) + "): refused before decoding";
}

std::string ReadWholeFile(const std::string& path, std::vector<unsigned char>* buf) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "is missing";
  const std::string kind = NotARegularFile(path);
  if (!kind.empty()) return kind;
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be opened (unreadable)";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return "cannot be read";
  if (size == 0) return "is empty (0 bytes)";
  in.seekg(0, std::ios::beg);
  buf->resize(static_cast<size_t>(size));
  in.read(reinterpret_cast<char*>(buf->data()), size);
  if (in.gcount() != size) return "could not be read completely";
  return "";
}

std::string TypeName(const cv::Mat& m) {
  const char* depth_names[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(depth_names[m.depth()]) + "C" + std::to_string(m.channels());
}

}  // namespace

std::string DecodeImageFile(const std::string& path, cv::Mat* image, long max_pixels) {
  *image = cv::Mat();
  std::vector<unsigned char> buf;
  std::string error = ReadWholeFile(path, &buf);
  if (!error.empty()) return "image " + path + " " + error;

  const bool is_png = buf.size() >= 8 && std::memcmp(buf.data(), kPngSignature, 8) == 0;
  const bool is_jpeg = buf.size() >= 3 && buf[0] == 0xFF && buf[1] == 0xD8 && buf[2] == 0xFF;
  if (!is_png && !is_jpeg) {
    // OpenCV would hand anything else to whichever decoder claims it: DICOM (GDCM), JPEG 2000,
    // OpenEXR, ... Some of those assert (abort the process) on malformed data (fuzz finding
    // tests/fuzz/regressions/png/): the readers take PNG and JPEG only.
    char first[40];
    std::snprintf(first, sizeof(first), "%02x %02x %02x %02x", buf[0], buf.size() > 1 ? buf[1] : 0,
                  buf.size() > 2 ? buf[2] : 0, buf.size() > 3 ? buf[3] : 0);
    return "image " + path + " cannot be decoded (not a PNG or JPEG file: it starts with bytes " + first + ")";
  }
  PngHeader header;
  if (is_png) {
    error = CheckPngStructure(buf, &header);
    if (!error.empty()) return "image " + path + " " + error;
    // IHDR's fields are 31-bit unsigned: read as int, a larger one is negative and libpng refuses it.
    error = TooLarge(header.width, header.height, max_pixels);
    if (!error.empty()) return "image " + path + " " + error;
  } else if (is_jpeg && !JpegHasEnd(buf)) {
    return "image " + path + " is truncated (JPEG without end-of-image marker)";
  } else {
    long width = 0, height = 0;
    if (JpegSize(buf, &width, &height)) {
      error = TooLarge(width, height, max_pixels);
      if (!error.empty()) return "image " + path + " " + error;
    }
  }

  try {
    *image = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    *image = cv::Mat();
    return "image " + path + " cannot be decoded (" + e.what() + ")";
  }
  if (image->empty()) return "image " + path + " cannot be decoded (unknown format or corrupt data)";
  if (is_png && (image->cols != header.width || image->rows != header.height)) {
    const std::string got = std::to_string(image->cols) + "x" + std::to_string(image->rows);
    *image = cv::Mat();
    return "image " + path + " decoded to " + got + " but its PNG header says " + std::to_string(header.width) + "x" +
           std::to_string(header.height);
  }
  return "";
}

std::string LoadColorImage(const std::string& path, cv::Mat* image, bool* converted_gray, long max_pixels) {
  *converted_gray = false;
  cv::Mat raw;
  std::string error = DecodeImageFile(path, &raw, max_pixels);
  if (!error.empty()) return "colour " + error;
  if (raw.depth() != CV_8U) {
    return "colour image " + path + " is not 8-bit (found " + TypeName(raw) + ")";
  }
  switch (raw.channels()) {
    case 3:
      *image = raw;
      return "";
    case 1:
      cv::cvtColor(raw, *image, cv::COLOR_GRAY2BGR);
      *converted_gray = true;
      return "";
    case 4:
      cv::cvtColor(raw, *image, cv::COLOR_BGRA2BGR);
      return "";
    default:
      return "colour image " + path + " has " + std::to_string(raw.channels()) + " channels (expected 3)";
  }
}

std::string LoadDepthImage(const std::string& path, cv::Mat* image, long max_pixels) {
  std::string error = DecodeImageFile(path, image, max_pixels);
  if (!error.empty()) return "depth " + error;
  if (image->type() != CV_16UC1) {
    const std::string found = TypeName(*image);
    *image = cv::Mat();
    return "depth image " + path + " is not 16-bit single-channel (found " + found + ")";
  }
  return "";
}

}  // namespace mmvo
