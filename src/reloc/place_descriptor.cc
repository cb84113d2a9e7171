#include "mmvo/reloc/place_descriptor.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

class ThumbnailDescriptor : public PlaceDescriptor {
 public:
  explicit ThumbnailDescriptor(const PlaceOptions& o) : o_(o) {}
  std::string Name() const override { return "thumbnail"; }

  cv::Mat Describe(const cv::Mat& image) const override {
    if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
      throw InvalidInput("place descriptor 'thumbnail': needs an 8-bit image with 1 or 3 channels");
    }
    // Area averaging over every 4th pixel of every 4th row (16 of each thumbnail pixel's 256 at
    // 640x480 -> 40x30): a fifth of the full area average's time, and the blur below smooths what the
    // subsampling aliases.
    cv::Mat sub, small;
    const cv::Size sub_size(std::max(o_.width, image.cols / 4), std::max(o_.height, image.rows / 4));
    cv::resize(image, sub, sub_size, 0, 0, cv::INTER_NEAREST);
    cv::resize(sub, small, cv::Size(o_.width, o_.height), 0, 0, cv::INTER_AREA);
    if (small.channels() == 3) cv::cvtColor(small, small, cv::COLOR_BGR2GRAY);
    cv::Mat f;
    small.convertTo(f, CV_32F);
    if (o_.blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(0, 0), o_.blur_sigma, o_.blur_sigma, cv::BORDER_REFLECT);
    f -= cv::mean(f)[0];
    const double norm = cv::norm(f);
    // A flat image (black, or one colour) has no place: the zero vector, similar to nothing.
    if (norm > 1e-3 * f.total())
      f /= norm;
    else
      f.setTo(0.f);
    return f.reshape(1, 1).clone();
  }

  double Similarity(const cv::Mat& a, const cv::Mat& b) const override {
    if (a.empty() || b.empty() || a.total() != b.total() || a.type() != CV_32F || b.type() != CV_32F) return -1.0;
    return a.dot(b);
  }

 private:
  PlaceOptions o_;
};

struct Entry {
  const char* name;
  std::unique_ptr<PlaceDescriptor> (*create)(const PlaceOptions&);
};

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table{
      {"thumbnail",
       [](const PlaceOptions& o) -> std::unique_ptr<PlaceDescriptor> {
         return std::make_unique<ThumbnailDescriptor>(o);
       }},
  };
  return table;
}

}  // namespace

std::vector<std::string> RegisteredPlaceDescriptors() {
  std::vector<std::string> names;
  for (const Entry& e : Table()) names.push_back(e.name);
  return names;
}

std::unique_ptr<PlaceDescriptor> CreatePlaceDescriptor(const PlaceOptions& options) {
  for (const Entry& e : Table()) {
    if (options.method == e.name) return e.create(options);
  }
  std::string names;
  for (const Entry& e : Table()) names += std::string(names.empty() ? "" : ", ") + e.name;
  throw ConfigError("tracker.reloc.place.method: unknown place descriptor '" + options.method +
                    "' (registered: " + names + ")");
}

}  // namespace mmvo
