#include "fuzz/fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "io/image_file.h"
#include "mmvo/core/camera.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/imu_io.h"
#include "mmvo/io/indoormcd_dataset.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/io/tum_dataset.h"
#include "mmvo/pipeline/pipeline_config.h"

namespace mmvo::fuzz {

namespace {

// Quiet: the parsers log what they skip, and a fuzzer runs them millions of times.
void QuietOnce() {
  static const bool quiet = [] {
    SetLogLevel("off");
    return true;
  }();
  (void)quiet;
}

std::string WriteScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = ScratchPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `fn`; an mmvo::Error is the parser's answer to bad input, not a finding.
template <typename Fn>
int Expect(Fn&& fn) {
  QuietOnce();
  try {
    fn();
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace

std::string ScratchPath(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp");
  return dir + "/mmvo_fuzz_" + std::to_string(::getpid()) + "_" + name;
}

int TumList(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("rgb.txt", data, size);
  return Expect([&] { ReadTumImageList(path, "/nonexistent"); });
}

int Trajectory(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("trajectory.txt", data, size);
  return Expect([&] {
    // The first byte picks the form: TUM (no header, increasing) or IndoorMCD gt.txt (2 header lines).
    TrajectoryReadOptions o;
    if (size > 0 && (data[0] & 1)) o.skip_header_lines = 2;
    if (size > 0 && (data[0] & 2)) o.require_increasing = false;
    ReadTumTrajectory(path, o);
  });
}

int Imu(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("imu.txt", data, size);
  Expect([&] { ReadImuFile(path); });
  Expect([&] { ReadAccelerometerFile(path); });
  // The other forms of dataset.imu: nanosecond stamps last, deg/s and g, a header line and an
  // ignored column; and the same bytes as separate gyro / accelerometer streams (split at the
  // first blank line).
  ImuFileFormat f;
  f.columns = {"ax", "ay", "az", "gx", "gy", "gz", "skip", "t"};
  f.timestamp_unit = "ns";
  f.gyro_unit = "deg_s";
  f.accel_unit = "g";
  f.header_lines = 1;
  Expect([&] { ReadImuFile(path, f); });
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = std::min(text.find("\n\n"), text.size());
  const std::string gyro = WriteScratch("gyro.txt", data, split);
  const std::string accel = WriteScratch("accel.txt", data + split, size - split);
  ImuFileFormat separate;
  separate.timestamp_unit = "us";
  return Expect([&] { ReadSeparateImuFiles(gyro, accel, separate); });
}

int PipelineConfig(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("config.yaml", data, size);
  return Expect([&] { LoadPipelineConfig(path); });
}

int ConfigOverride(const uint8_t* data, size_t size) {
  static const mmvo::PipelineConfig base = [] {
    QuietOnce();
    return LoadPipelineConfig(kDefaultConfigName);
  }();
  std::vector<std::string> assignments;
  std::stringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  while (std::getline(lines, line) && assignments.size() < 16) assignments.push_back(line);
  mmvo::PipelineConfig config = base;
  return Expect([&] { ApplyConfigOverrides(assignments, &config); });
}

int CameraYaml(const uint8_t* data, size_t size) {
  const std::string path = WriteScratch("camera.yaml", data, size);
  return Expect([&] { LoadCamera(path); });
}

int Png(const uint8_t* data, size_t size) {
  QuietOnce();
  const std::string path = WriteScratch("image.png", data, size);
  cv::Mat image;
  bool gray = false;
  // Loader failures are strings, never exceptions: a throw of any kind is a finding here.
  (void)LoadColorImage(path, &image, &gray);
  (void)LoadDepthImage(path, &image);
  return 0;
}

int NanosecondNames(const uint8_t* data, size_t size) {
  QuietOnce();
  namespace fs = std::filesystem;
  const fs::path dir = ScratchPath("images");
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  // One file name per input line (at most 16, without '/' or NUL); the folder is what the reader lists.
  std::stringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  for (int n = 0; std::getline(lines, line) && n < 16; ++n) {
    if (line.empty() || line.size() > 200 || line == "." || line == ".." ||
        line.find_first_of(std::string("/\0", 2)) != std::string::npos) {
      continue;
    }
    std::ofstream(dir / line).put('x');
  }
  const int r = Expect([&] { ListNanosecondImages(dir.string()); });
  fs::remove_all(dir, ec);
  return r;
}

const std::vector<FuzzTarget>& AllTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"tum_list", TumList},
      {"trajectory", Trajectory},
      {"imu", Imu},
      {"pipeline_config", PipelineConfig},
      {"config_override", ConfigOverride},
      {"camera_yaml", CameraYaml},
      {"png", Png},
      {"nanosecond_names", NanosecondNames},
  };
  return targets;
}

}  // namespace mmvo::fuzz
