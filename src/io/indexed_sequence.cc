#include "io/indexed_sequence.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <utility>

#include "io/image_file.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/logging.h"

namespace mmvo {
namespace {

std::string SizeOf(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

class IndexedSequenceReader : public SequenceReader {
 public:
  explicit IndexedSequenceReader(SequenceIndex index) : index_(std::move(index)), log_(Logger("io")) {
    if (!(index_.depth_scale > 0.0)) {
      throw InvalidInput(index_.name + ": depth scale must be positive (raw units per metre), got " +
                         std::to_string(index_.depth_scale));
    }
  }

  std::string Name() const override { return index_.name; }
  int NumFrames() const override { return static_cast<int>(index_.frames.size()); }
  const Trajectory& GroundTruth() const override { return index_.ground_truth; }
  const ImuSamples& Imu() const override { return index_.imu; }
  std::string CalibrationFile() const override { return index_.calibration_file; }
  std::vector<std::string> InputFiles() const override {
    std::vector<std::string> out = index_.index_files;
    if (!index_.calibration_file.empty()) out.push_back(index_.calibration_file);
    for (const IndexedFrame& f : index_.frames) {
      out.push_back(f.color.path);
      if (!f.depth.path.empty()) out.push_back(f.depth.path);
    }
    return out;
  }

  std::vector<double> FrameTimestamps() const override {
    std::vector<double> out;
    out.reserve(index_.frames.size());
    for (const auto& f : index_.frames) out.push_back(f.color.timestamp_s);
    return out;
  }

  // On kCorrupt, *frame keeps the index, timestamps and path of the bad frame, with empty images.
  ReadResult Next(RgbdFrame* frame) override {
    if (cursor_ >= index_.frames.size()) return {ReadStatus::kEnd, ""};
    const int index = static_cast<int>(cursor_++);
    const IndexedFrame& f = index_.frames[static_cast<size_t>(index)];
    *frame = RgbdFrame();
    frame->index = index;
    frame->timestamp_s = f.color.timestamp_s;
    frame->depth_timestamp_s = f.depth.timestamp_s;
    frame->depth_scale = index_.depth_scale;
    frame->color_path = f.color.path;

    bool converted_gray = false;
    std::string error = LoadColorImage(f.color.path, &frame->color, &converted_gray, index_.max_image_pixels);
    if (error.empty() && !f.depth.path.empty()) {
      error = LoadDepthImage(f.depth.path, &frame->depth_raw, index_.max_image_pixels);
    }
    if (error.empty() && !frame->depth_raw.empty() && frame->color.size() != frame->depth_raw.size()) {
      error = "colour image " + f.color.path + " is " + SizeOf(frame->color) + " but depth image " + f.depth.path +
              " is " + SizeOf(frame->depth_raw);
    }
    if (!error.empty()) {
      frame->color = cv::Mat();
      frame->depth_raw = cv::Mat();
      return {ReadStatus::kCorrupt, "frame " + std::to_string(index) + ": " + error};
    }
    if (converted_gray) WarnGray(f.color.path);
    return {ReadStatus::kOk, ""};
  }

 private:
  // Grayscale colour images are usable (features run on gray anyway), so they are converted rather
  // than rejected; one warning per sequence keeps a fully gray sequence from flooding the log.
  void WarnGray(const std::string& path) {
    if (gray_frames_++ == 0) {
      log_->warn("{}: colour image {} is 1-channel; converted to BGR (further ones logged at debug)", index_.name,
                 path);
    } else {
      log_->debug("{}: colour image {} is 1-channel; converted to BGR", index_.name, path);
    }
  }

  SequenceIndex index_;
  std::shared_ptr<spdlog::logger> log_;
  size_t cursor_ = 0;
  int gray_frames_ = 0;
};

}  // namespace

std::vector<IndexedFrame> AssociateColorDepth(const std::vector<StampedFile>& color,
                                              const std::vector<StampedFile>& depth, double max_diff_s,
                                              bool keep_unpaired, const std::string& sequence,
                                              const std::string& color_source, const std::string& depth_source) {
  std::vector<double> tc, td;
  tc.reserve(color.size());
  td.reserve(depth.size());
  for (const auto& c : color) tc.push_back(c.timestamp_s);
  for (const auto& d : depth) td.push_back(d.timestamp_s);
  const auto pairs = AssociateTimestamps(tc, td, max_diff_s);
  if (pairs.empty()) {
    char diff[32];
    std::snprintf(diff, sizeof(diff), "%g", max_diff_s);
    throw IoError(sequence + ": no colour image of " + color_source + " (" + std::to_string(color.size()) +
                  " listed) has a depth image of " + depth_source + " (" + std::to_string(depth.size()) +
                  " listed) within " + diff + " s");
  }
  // Pairs come sorted by colour index; unpaired colour images fill the gaps in colour-time order.
  std::vector<int> partner(color.size(), -1);
  for (const auto& [ic, id] : pairs) partner[ic] = static_cast<int>(id);
  std::vector<IndexedFrame> frames;
  frames.reserve(color.size());
  for (size_t ic = 0; ic < color.size(); ++ic) {
    if (partner[ic] >= 0) {
      frames.push_back({color[ic], depth[static_cast<size_t>(partner[ic])]});
    } else if (keep_unpaired) {
      frames.push_back({color[ic], StampedFile{color[ic].timestamp_s, ""}});
    }
  }
  const size_t unpaired = color.size() - pairs.size();
  Logger("io")->info("{}: {} colour/depth pairs within {} s; {} of {} colour images without depth {}", sequence,
                     pairs.size(), max_diff_s, unpaired, color.size(), keep_unpaired ? "kept (no depth)" : "dropped");
  return frames;
}

std::string SequenceNameOf(const std::string& dir) {
  std::filesystem::path p = std::filesystem::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().empty() ? dir : p.filename().string();
}

void RequireDirectory(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return;
  if (std::filesystem::exists(path, ec)) throw IoError(path, 0, what + " is not a directory");
  throw IoError(path, 0, what + " not found");
}

bool OptionalSequenceFile(const std::string& path, const std::string& what) {
  const std::string kind = NotARegularFile(path);
  if (!kind.empty()) throw IoError(path, 0, what + " " + kind);
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

std::unique_ptr<SequenceReader> MakeIndexedSequenceReader(SequenceIndex index) {
  return std::make_unique<IndexedSequenceReader>(std::move(index));
}

}  // namespace mmvo
