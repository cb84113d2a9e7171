#include "common/test_support.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mmvo/config/yaml_options.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace fs = std::filesystem;

namespace mmvo::test {

namespace {

// MMVO_TEST_OPENCV_THREADS=N sets OpenCV's worker threads before any test (0: OpenCV runs serially).
// ThreadSanitizer runs use 0: OpenCV's pool (TBB) is not instrumented, so TSan would report its
// hand-offs as races; with it off, TSan checks MMVO's own threads (replay modes, bundle adjustment).
const bool kOpenCvThreadsSet = [] {
  if (const char* n = std::getenv("MMVO_TEST_OPENCV_THREADS")) cv::setNumThreads(std::atoi(n));
  return true;
}();

}  // namespace

CameraOptions TumFr1Camera() {
  CameraOptions o;
  o.fx = 517.3;
  o.fy = 516.5;
  o.cx = 318.6;
  o.cy = 255.3;
  o.k1 = 0.2624;
  o.k2 = -0.9531;
  o.p1 = -0.0054;
  o.p2 = 0.0026;
  o.k3 = 1.1633;
  return o;
}

std::string SourceDir() { return MMVO_SOURCE_DIR; }

std::string SharedDataDir() {
  const fs::path p = fs::path(MMVO_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::exists(p) ? fs::canonical(p).string() : std::string();
}

std::string MakeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path dir =
      fs::path(MMVO_BINARY_DIR) / "tmp" / (tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct MemorySequence::Data {
  std::string name, calibration;
  std::vector<RgbdFrame> frames;
  Trajectory ground_truth;
  ImuSamples imu;
};

MemorySequence::MemorySequence(SequenceReader& source) {
  auto data = std::make_shared<Data>();
  data->name = source.Name();
  data->calibration = source.CalibrationFile();
  data->ground_truth = source.GroundTruth();
  data->imu = source.Imu();
  RgbdFrame f;
  for (ReadResult r = source.Next(&f); r.status != ReadStatus::kEnd; r = source.Next(&f)) {
    if (r.status != ReadStatus::kOk) continue;
    RgbdFrame copy = f;  // readers may reuse their image buffers
    copy.color = f.color.clone();
    copy.depth_raw = f.depth_raw.clone();
    data->frames.push_back(std::move(copy));
  }
  data_ = std::move(data);
}

std::string MemorySequence::Name() const { return data_->name; }
int MemorySequence::NumFrames() const { return static_cast<int>(data_->frames.size()); }
ReadResult MemorySequence::Next(RgbdFrame* frame) {
  if (next_ >= data_->frames.size()) return {ReadStatus::kEnd, ""};
  *frame = data_->frames[next_++];
  return {ReadStatus::kOk, ""};
}
const Trajectory& MemorySequence::GroundTruth() const { return data_->ground_truth; }
const ImuSamples& MemorySequence::Imu() const { return data_->imu; }
std::vector<double> MemorySequence::FrameTimestamps() const {
  std::vector<double> t;
  for (const RgbdFrame& f : data_->frames) t.push_back(f.timestamp_s);
  return t;
}
std::string MemorySequence::CalibrationFile() const { return data_->calibration; }

RenderedScene RenderOnce(const SyntheticOptions& options) {
  static std::deque<std::pair<std::string, RenderedScene>> cache;
  SyntheticOptions copy = options;
  const std::string key = DumpYaml(VisitOf(&copy));
  for (const auto& [k, scene] : cache) {
    if (k == key) return scene;
  }
  SyntheticSequence seq(options);
  cache.emplace_back(key, RenderedScene{MemorySequence(seq), seq.camera()});
  if (cache.size() > 2) cache.pop_front();
  return cache.back().second;
}

}  // namespace mmvo::test
