#include "mmvo/io/trajectory_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <sstream>

#include "mmvo/core/error.h"
#include "io/text_lines.h"

namespace mmvo {

Trajectory ReadTumTrajectory(const std::string& path, const TrajectoryReadOptions& options) {
  Trajectory out;
  ForEachDataLine(path, options.skip_header_lines, [&](const DataLine& line) {
    const std::vector<double> v = ParseNumbers(line, 8);
    const Quat q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-9) throw IoError(path, line.number, "quaternion is zero");
    if (options.require_increasing && !out.empty() && !(v[0] > out.back().timestamp_s)) {
      throw IoError(path, line.number, "timestamp " + line.fields[0] + " does not increase");
    }
    out.push_back({v[0], MakeIsometry(q, Vec3(v[1], v[2], v[3]))});
  });
  return out;
}

std::string FormatTumLine(const StampedPose& pose) {
  const Quat q(pose.T_world_cam.linear());
  const Vec3 t = pose.T_world_cam.translation();
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.6f %.7f %.7f %.7f %.7f %.7f %.7f %.7f", pose.timestamp_s, t.x(),
                t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

TumTrajectoryWriter::TumTrajectoryWriter(const std::string& path, const std::string& header_comment)
    : path_(path), out_(path) {
  if (!out_) throw IoError(path, 0, std::string("cannot open trajectory file for writing: ") + std::strerror(errno));
  if (!header_comment.empty()) out_ << "# " << header_comment << "\n";
  out_ << "# timestamp tx ty tz qx qy qz qw\n";
  out_.flush();
  if (!out_) throw IoError(path, 0, "write failed (disk full?)");
}

void TumTrajectoryWriter::Write(const StampedPose& pose) {
  out_ << FormatTumLine(pose) << "\n";
  out_.flush();
  if (!out_) throw IoError(path_, 0, "write failed (disk full?)");
}

void TumTrajectoryWriter::Write(int origin_id, const StampedPose& pose) {
  if (origin_id != origin_id_) {
    WriteComment("origin " + std::to_string(origin_id));
    origin_id_ = origin_id;
  }
  Write(pose);
}

void TumTrajectoryWriter::WriteComment(const std::string& text) {
  std::string line = text;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  out_ << "# " << line << "\n";
  out_.flush();
  if (!out_) throw IoError(path_, 0, "write failed (disk full?)");
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  TumTrajectoryWriter writer(path);
  for (const auto& p : trajectory) writer.Write(p);
}

}  // namespace mmvo
