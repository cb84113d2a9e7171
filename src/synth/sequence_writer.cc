#include "mmvo/synth/sequence_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

constexpr double kTumDepthScale = 5000.0;
constexpr double kIndoorMcdDepthScale = 1000.0;

void MakeDirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), 0, "cannot create directory: " + ec.message());
}

// A text file that throws IoError naming itself when a write fails.
class TextFile {
 public:
  explicit TextFile(const fs::path& path) : path_(path.string()), out_(path) {
    if (!out_) throw IoError(path_, 0, "cannot open for writing");
  }
  TextFile& Line(const std::string& line) {
    out_ << line << '\n';
    if (!out_) throw IoError(path_, 0, "write failed");
    return *this;
  }
  void Close() {
    out_.close();
    if (!out_) throw IoError(path_, 0, "write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

std::string StampName(double t_s) { return Format("%.6f", t_s); }

std::string NanosecondName(double t_s) { return std::to_string(static_cast<long long>(std::llround(t_s * 1e9))); }

// `key:` followed by the options' YAML indented under it.
std::string NestedYaml(const std::string& key, const std::string& yaml) {
  std::istringstream in(yaml);
  std::string out = key + ":\n", line;
  while (std::getline(in, line)) out += "  " + line + "\n";
  return out;
}

void WriteCameraYaml(const fs::path& path, const PinholeCamera& camera, double depth_scale) {
  CameraOptions o = camera.options();
  o.depth_scale = depth_scale;
  TextFile f(path);
  f.Line("# Camera of a synthetic MMVO sequence (mmvo_synth): ideal pinhole.");
  f.Line(NestedYaml("camera", DumpYaml(VisitOf(&o))));
  f.Close();
}

void WriteOptionsYaml(const fs::path& path, SyntheticOptions options) {
  TextFile f(path);
  f.Line("# Options this synthetic sequence was made with (mmvo_synth --config).");
  f.Line(NestedYaml("synthetic", DumpYaml(VisitOf(&options))));
  f.Close();
}

void WritePng(const fs::path& path, const cv::Mat& image, int compression) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image, {cv::IMWRITE_PNG_COMPRESSION, compression});
  } catch (const cv::Exception& e) {
    throw IoError(path.string(), 0, std::string("cannot write image: ") + e.what());
  }
  if (!ok) throw IoError(path.string(), 0, "cannot write image");
}

// Encodes the colour and the depth image at the same time: PNG encoding is single-threaded and
// costs more than rendering a frame.
void WritePngPair(const fs::path& color_path, const cv::Mat& color, const fs::path& depth_path, const cv::Mat& depth,
                  int compression) {
  std::string errors[2];
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      try {
        WritePng(i == 0 ? color_path : depth_path, i == 0 ? color : depth, compression);
      } catch (const IoError& e) {
        errors[i] = e.what();
      }
    }
  });
  for (const std::string& e : errors) {
    if (!e.empty()) throw IoError(e);
  }
}

cv::Mat DepthInScale(const RgbdFrame& frame, double depth_scale) {
  if (frame.depth_scale == depth_scale) return frame.depth_raw;
  cv::Mat out;
  frame.depth_raw.convertTo(out, CV_16U, depth_scale / frame.depth_scale);
  return out;
}

std::string ImuLine(const ImuSample& s) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f", s.timestamp_s, s.gyro_rad_s.x(),
                s.gyro_rad_s.y(), s.gyro_rad_s.z(), s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z());
  return buf;
}

void WriteImu(const fs::path& path, const ImuSamples& imu, const std::string& header) {
  TextFile f(path);
  f.Line(header);
  for (const ImuSample& s : imu) f.Line(ImuLine(s));
  f.Close();
}

void CheckOptions(const SequenceWriteOptions& o) {
  if (!(o.groundtruth_rate_hz >= 0.0)) throw InvalidInput("groundtruth_rate_hz must be >= 0");
  if (o.png_compression < 0 || o.png_compression > 9) throw InvalidInput("png_compression must be 0-9");
}

}  // namespace

Trajectory GroundTruthPoses(const SyntheticSequence& sequence, double rate_hz) {
  if (rate_hz <= 0.0) return sequence.GroundTruth();
  const std::vector<double> stamps = sequence.FrameTimestamps();
  // The 1e-6 keeps grid points that land exactly on the margin despite rounding.
  const auto k0 = static_cast<long long>(std::ceil((stamps.front() - 0.05) * rate_hz - 1e-6));
  const auto k1 = static_cast<long long>(std::floor((stamps.back() + 0.05) * rate_hz + 1e-6));
  Trajectory out;
  for (long long k = k0; k <= k1; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    out.push_back({t, sequence.trajectory().Pose(t)});
  }
  return out;
}

ImuSamples ImuAsWritten(const ImuSamples& imu) {
  ImuSamples out;
  out.reserve(imu.size());
  for (const ImuSample& s : imu) {
    const std::string line = ImuLine(s);
    double v[7];
    const char* p = line.c_str();
    for (double& x : v) {
      char* end = nullptr;
      x = std::strtod(p, &end);
      p = end;
    }
    ImuSample r = s;
    r.timestamp_s = v[0];
    r.gyro_rad_s = Vec3(v[1], v[2], v[3]);
    r.accel_m_s2 = Vec3(v[4], v[5], v[6]);
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> SequenceLayouts() { return {"tum", "indoormcd"}; }

void ApplyLayoutDefaults(const std::string& layout, SyntheticOptions* options) {
  if (layout == "indoormcd") {
    options->fps = 15.0;
    options->depth_scale = kIndoorMcdDepthScale;
  } else if (layout == "tum") {
    options->fps = 30.0;
    options->depth_scale = kTumDepthScale;
  } else {
    throw ConfigError("layout: unknown value '" + layout + "'; valid values: tum, indoormcd");
  }
}

void CheckSequenceFolder(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InvalidInput("'" + dir + "' exists and is not a folder");
  }
  if (!force && fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) {
    throw InvalidInput("'" + dir + "' is not empty (use --force to write into it)");
  }
}

void WriteSequence(const std::string& layout, SyntheticSequence& sequence, const std::string& dir,
                   const SequenceWriteOptions& options, const WriteProgress& progress) {
  if (layout == "tum") return WriteTumRgbd(sequence, dir, options, progress);
  if (layout == "indoormcd") return WriteIndoorMcd(sequence, dir, options, progress);
  throw ConfigError("layout: unknown value '" + layout + "'; valid values: tum, indoormcd");
}

SequenceLayout FolderLayout(const std::string& name) {
  const std::vector<std::string> names = SequenceLayouts();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw ConfigError("layout: unknown value '" + name + "'; valid values: tum, indoormcd");
  }
  return {[name](SyntheticOptions* o) { ApplyLayoutDefaults(name, o); }, CheckSequenceFolder,
          [name](SyntheticSequence& s, const std::string& dir, const WriteProgress& progress) {
            WriteSequence(name, s, dir, {}, progress);
          }};
}

void WriteTumRgbd(SyntheticSequence& sequence, const std::string& dir_name, const SequenceWriteOptions& options,
                  const WriteProgress& progress) {
  CheckOptions(options);
  const fs::path dir(dir_name);
  MakeDirs(dir / "rgb");
  MakeDirs(dir / "depth");
  const std::string source = "# file: 'mmvo_synth " + sequence.Name() + "'";
  TextFile rgb(dir / "rgb.txt"), depth(dir / "depth.txt");
  rgb.Line("# color images").Line(source).Line("# timestamp filename");
  depth.Line("# depth maps").Line(source).Line("# timestamp filename");
  RgbdFrame frame;
  const int n = sequence.NumFrames();
  for (int i = 0; i < n; ++i) {
    sequence.RenderFrame(i, &frame);
    const std::string color_stamp = StampName(frame.timestamp_s);
    const std::string depth_stamp =
        StampName(std::round((frame.timestamp_s + options.tum_depth_offset_s) * 1e6) * 1e-6);
    WritePngPair(dir / "rgb" / (color_stamp + ".png"), frame.color, dir / "depth" / (depth_stamp + ".png"),
                 DepthInScale(frame, kTumDepthScale), options.png_compression);
    rgb.Line(color_stamp + " rgb/" + color_stamp + ".png");
    depth.Line(depth_stamp + " depth/" + depth_stamp + ".png");
    if (progress) progress(i + 1, n);
  }
  rgb.Close();
  depth.Close();

  TextFile gt(dir / "groundtruth.txt");
  gt.Line("# ground truth trajectory").Line(source).Line("# timestamp tx ty tz qx qy qz qw");
  for (const StampedPose& p : GroundTruthPoses(sequence, options.groundtruth_rate_hz)) {
    gt.Line(FormatTumLine(p));
  }
  gt.Close();
  if (!sequence.Imu().empty()) {
    TextFile acc(dir / "accelerometer.txt");
    acc.Line("# accelerometer data").Line(source).Line("# timestamp ax ay az");
    for (const ImuSample& s : sequence.Imu()) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f %.6f", s.timestamp_s, s.accel_m_s2.x(), s.accel_m_s2.y(),
                    s.accel_m_s2.z());
      acc.Line(buf);
    }
    acc.Close();
    WriteImu(dir / "imu.txt", sequence.Imu(), "# timestamp gx gy gz ax ay az");
  }
  WriteCameraYaml(dir / "camera.yaml", sequence.camera(), kTumDepthScale);
  WriteOptionsYaml(dir / "synthetic.yaml", sequence.options());
}

void WriteIndoorMcd(SyntheticSequence& sequence, const std::string& dir_name, const SequenceWriteOptions& options,
                    const WriteProgress& progress) {
  CheckOptions(options);
  const fs::path dir(dir_name);
  const fs::path front = dir / "front";
  MakeDirs(front / "rgb");
  MakeDirs(front / "depth");
  RgbdFrame frame;
  const int n = sequence.NumFrames();
  for (int i = 0; i < n; ++i) {
    sequence.RenderFrame(i, &frame);
    const std::string name = NanosecondName(frame.timestamp_s) + ".png";
    WritePngPair(front / "rgb" / name, frame.color, front / "depth" / name, DepthInScale(frame, kIndoorMcdDepthScale),
                 options.png_compression);
    if (progress) progress(i + 1, n);
  }
  TextFile gt(dir / "gt.txt");
  gt.Line("# ground truth of " + sequence.Name() + " (mmvo_synth), camera-to-world")
      .Line("# timestamp tx ty tz qx qy qz qw");
  for (const StampedPose& p : GroundTruthPoses(sequence, options.groundtruth_rate_hz)) {
    gt.Line(FormatTumLine(p));
  }
  gt.Close();
  if (!sequence.Imu().empty()) WriteImu(dir / "imu.txt", sequence.Imu(), "# timestamp_s gx gy gz ax ay az");
  WriteCameraYaml(front / "camera.yaml", sequence.camera(), kIndoorMcdDepthScale);
  WriteOptionsYaml(dir / "synthetic.yaml", sequence.options());
}

}  // namespace mmvo
