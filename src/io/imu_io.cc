#include "mmvo/io/imu_io.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "io/text_lines.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/options.h"

namespace mmvo {
namespace {

constexpr double kStandardGravity = 9.80665;

// Column positions of one file: index per name, and the number of fields a line needs.
struct Layout {
  std::map<std::string, size_t> at;
  size_t fields = 0;
};

Layout MakeLayout(const std::vector<std::string>& columns) {
  Layout l;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] != "skip") l.at[columns[i]] = i;
  }
  l.fields = columns.size();
  return l;
}

// Checks a column list: only known names, each of `needed` exactly once, no other sensor's names.
void CheckColumns(const std::vector<std::string>& columns, const std::vector<std::string>& needed,
                  const std::string& key) {
  static const std::vector<std::string> known = {"t", "gx", "gy", "gz", "ax", "ay", "az", "skip"};
  for (const std::string& c : columns) {
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      throw ConfigError(key + ": unknown column '" + c + "' (known: t gx gy gz ax ay az skip)");
    }
    if (c != "skip" && std::find(needed.begin(), needed.end(), c) == needed.end()) {
      throw ConfigError(key + ": column '" + c + "' does not belong in this file");
    }
  }
  for (const std::string& n : needed) {
    const auto count = std::count(columns.begin(), columns.end(), n);
    if (count != 1) {
      throw ConfigError(key + ": column '" + n + "' must appear exactly once (found " + std::to_string(count) + ")");
    }
  }
}

double TimestampScale(const std::string& unit) {
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  if (unit == "ns") return 1e-9;
  return 1.0;
}

double ParseStampValue(const DataLine& line, size_t index, const std::string& unit) {
  const std::string& s = line.fields.at(index);
  if (unit != "s" && !s.empty() && s.find_first_not_of("0123456789") == std::string::npos) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (errno == 0 && *end == '\0') {
      const long long per_second = unit == "ns" ? 1000000000LL : unit == "us" ? 1000000LL : 1000LL;
      return static_cast<double>(v / per_second) +
             static_cast<double>(v % per_second) / static_cast<double>(per_second);
    }
  }
  return ParseNumber(line, index) * TimestampScale(unit);
}

// A timestamp field in seconds, in the plausible range (CheckTimestamp). Integer stamps in ns/us/ms
// are split into whole seconds and the rest so that no digit is lost to double rounding before the
// division (ParseStampValue).
double ParseStamp(const DataLine& line, size_t index, const std::string& unit) {
  const double t = ParseStampValue(line, index, unit);
  CheckTimestamp(line, index, t);
  return t;
}

void RequireFields(const DataLine& line, size_t count) {
  if (line.fields.size() != count) {
    throw IoError(*line.path, line.number,
                  "expected " + std::to_string(count) + " fields, found " + std::to_string(line.fields.size()));
  }
}

void RequireIncreasing(const ImuSamples& samples, double t, const DataLine& line, size_t field) {
  if (!samples.empty() && !(t > samples.back().timestamp_s)) {
    throw IoError(*line.path, line.number, "timestamp " + line.fields[field] + " does not increase");
  }
}

Vec3 ParseVec(const DataLine& line, const Layout& l, const char* x, const char* y, const char* z, double scale) {
  return scale * Vec3(ParseNumber(line, l.at.at(x)), ParseNumber(line, l.at.at(y)), ParseNumber(line, l.at.at(z)));
}

double GyroScale(const ImuFileFormat& f) { return f.gyro_unit == "deg_s" ? DegToRad(1.0) : 1.0; }
double AccelScale(const ImuFileFormat& f) { return f.accel_unit == "g" ? kStandardGravity : 1.0; }

// Reads one file with the given columns; `gyro` / `accel` say which readings it has.
ImuSamples ReadColumns(const std::string& path, const std::vector<std::string>& columns, const ImuFileFormat& format,
                       bool gyro, bool accel) {
  const Layout l = MakeLayout(columns);
  ImuSamples out;
  ForEachDataLine(path, format.header_lines, [&](const DataLine& line) {
    RequireFields(line, l.fields);
    ImuSample s;
    s.timestamp_s = ParseStamp(line, l.at.at("t"), format.timestamp_unit);
    RequireIncreasing(out, s.timestamp_s, line, l.at.at("t"));
    if (gyro) s.gyro_rad_s = ParseVec(line, l, "gx", "gy", "gz", GyroScale(format));
    if (accel) s.accel_m_s2 = ParseVec(line, l, "ax", "ay", "az", AccelScale(format));
    s.has_gyro = gyro;
    s.has_accel = accel;
    out.push_back(s);
  });
  return out;
}

}  // namespace

void ImuFileFormat::Visit(OptionVisitor& v) {
  v.Field("columns", &columns, "columns of the combined IMU file (t gx gy gz ax ay az skip)");
  v.Field("gyro_columns", &gyro_columns, "columns of a separate gyro file (t gx gy gz skip)");
  v.Field("accel_columns", &accel_columns, "columns of a separate accelerometer file (t ax ay az skip)");
  v.Field("timestamp_unit", &timestamp_unit, "unit of IMU timestamps", {"s", "ms", "us", "ns"});
  v.Field("gyro_unit", &gyro_unit, "unit of gyro readings", {"rad_s", "deg_s"});
  v.Field("accel_unit", &accel_unit, "unit of accelerometer readings (g = 9.80665 m/s^2)", {"m_s2", "g"});
  v.Field("header_lines", &header_lines, "lines skipped at the top of each IMU file", Range::Closed(0, 1000));
  v.Field("gyro_file", &gyro_file, "separate gyro file relative to the sequence (\"\" = none)");
  v.Field("accel_file", &accel_file, "separate accelerometer file relative to the sequence");
}

void ImuFileFormat::Validate() const {
  ImuFileFormat copy = *this;
  CheckRanges(VisitOf(&copy), "dataset.imu");
  CheckColumns(columns, {"t", "gx", "gy", "gz", "ax", "ay", "az"}, "dataset.imu.columns");
  CheckColumns(gyro_columns, {"t", "gx", "gy", "gz"}, "dataset.imu.gyro_columns");
  CheckColumns(accel_columns, {"t", "ax", "ay", "az"}, "dataset.imu.accel_columns");
  if (gyro_file.empty() != accel_file.empty()) {
    throw ConfigError(std::string("dataset.imu.") + (gyro_file.empty() ? "gyro_file" : "accel_file") +
                      ": separate IMU streams need both gyro_file and accel_file");
  }
}

ImuSamples ReadImuFile(const std::string& path, const ImuFileFormat& format) {
  format.Validate();
  return ReadColumns(path, format.columns, format, true, true);
}

ImuSamples ReadAccelerometerFile(const std::string& path) {
  ImuFileFormat tum;
  return ReadColumns(path, tum.accel_columns, tum, false, true);
}

ImuSamples ReadSeparateImuFiles(const std::string& gyro_path, const std::string& accel_path,
                                const ImuFileFormat& format, double max_accel_gap_s, int* dropped) {
  format.Validate();
  const ImuSamples gyro = ReadColumns(gyro_path, format.gyro_columns, format, true, false);
  const ImuSamples accel = ReadColumns(accel_path, format.accel_columns, format, false, true);
  return MergeImuStreams(gyro, accel, max_accel_gap_s, dropped);
}

ImuSamples MergeImuStreams(const ImuSamples& gyro, const ImuSamples& accel, double max_accel_gap_s, int* dropped) {
  ImuSamples out;
  out.reserve(gyro.size());
  int left_out = 0;
  size_t j = 0;  // first accelerometer sample at or after the gyro stamp
  for (const ImuSample& g : gyro) {
    while (j < accel.size() && accel[j].timestamp_s < g.timestamp_s) ++j;
    ImuSample s = g;
    if (j < accel.size() && accel[j].timestamp_s == g.timestamp_s) {
      s.accel_m_s2 = accel[j].accel_m_s2;
    } else if (j > 0 && j < accel.size() && accel[j].timestamp_s - accel[j - 1].timestamp_s <= max_accel_gap_s) {
      const ImuSample& a = accel[j - 1];
      const ImuSample& b = accel[j];
      const double w = (g.timestamp_s - a.timestamp_s) / (b.timestamp_s - a.timestamp_s);
      s.accel_m_s2 = (1.0 - w) * a.accel_m_s2 + w * b.accel_m_s2;
    } else {
      ++left_out;
      continue;
    }
    s.has_accel = true;
    out.push_back(s);
  }
  if (dropped) *dropped = left_out;
  return out;
}

ImuSamples LoadSequenceImu(const std::string& root, const std::string& combined, const ImuFileFormat& format,
                           const std::string& name, std::vector<std::string>* files) {
  namespace fs = std::filesystem;
  const auto WarnIfEmpty = [&](const ImuSamples& samples, const std::string& what) {
    if (samples.empty()) {
      Logger("io")->warn("{}: {} gives no IMU sample (only comments or blank lines): the run is vision only", name,
                         what);
    }
  };
  if (!format.gyro_file.empty()) {
    const auto resolve = [&](const std::string& p) {
      return fs::path(p).is_absolute() ? p : (fs::path(root) / p).string();
    };
    int dropped = 0;
    const std::string gyro = resolve(format.gyro_file), accel = resolve(format.accel_file);
    if (files) *files = {gyro, accel};
    ImuSamples out = ReadSeparateImuFiles(gyro, accel, format, 0.1, &dropped);
    if (dropped > 0) {
      Logger("io")->warn(
          "{}: {} gyro sample(s) without accelerometer samples around them (outside "
          "{} or across a gap > 0.1 s) left out",
          name, dropped, format.accel_file);
    }
    WarnIfEmpty(out, gyro + " with " + accel);
    return out;
  }
  if (combined.empty()) return {};
  if (files) *files = {combined};
  ImuSamples out = ReadImuFile(combined, format);
  WarnIfEmpty(out, combined);
  return out;
}

}  // namespace mmvo
