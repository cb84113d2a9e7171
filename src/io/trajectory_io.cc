#include "mmvo/io/trajectory_io.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "io/text_lines.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/text_output.h"

namespace mmvo {

namespace {
constexpr double kQuaternionNormTolerance = 0.01;
}  // namespace

Trajectory ReadTumTrajectory(const std::string& path, const TrajectoryReadOptions& options) {
  Trajectory out;
  int off_unit = 0, first_off_line = 0;
  double first_off_norm = 0.0;
  ForEachDataLine(path, options.skip_header_lines, [&](const DataLine& line) {
    const std::vector<double> v = ParseNumbers(line, 8);
    CheckTimestamp(line, 0, v[0]);
    const Quat q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-9) throw IoError(path, line.number, "quaternion is zero");
    // Written with a few decimals a unit quaternion is off by ~1e-4 at most; farther is a writer's
    // mistake, which MakeIsometry's normalisation repairs as far as a direction is meant.
    if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance && off_unit++ == 0) {
      first_off_line = line.number;
      first_off_norm = q.norm();
    }
    if (options.require_increasing && !out.empty() && !(v[0] > out.back().timestamp_s)) {
      throw IoError(path, line.number, "timestamp " + line.fields[0] + " does not increase");
    }
    out.push_back({v[0], MakeIsometry(q, Vec3(v[1], v[2], v[3]))});
  });
  if (off_unit > 0) {
    Logger("io")->warn(
        "{}: {} pose(s) have a quaternion whose norm is not 1 (the first at line {}: {:.6g}); "
        "normalised",
        path, off_unit, first_off_line, first_off_norm);
  }
  return out;
}

std::string FormatTumLine(const StampedPose& pose) {
  const Quat q(pose.T_world_cam.linear());
  const Vec3 t = pose.T_world_cam.translation();
  return StrPrintf("%.6f %.7f %.7f %.7f %.7f %.7f %.7f %.7f", pose.timestamp_s, t.x(), t.y(), t.z(), q.x(), q.y(),
                   q.z(), q.w());
}

namespace {

// One comment line: a newline in `text` (a folder name may hold one) would end the comment and
// make the rest a malformed pose line.
std::string CommentLine(const std::string& text) {
  std::string line = "# " + text;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return line;
}

}  // namespace

TumTrajectoryWriter::TumTrajectoryWriter(const std::string& path, const std::string& header_comment)
    : out_(path, "trajectory file") {
  if (!header_comment.empty()) out_.WriteLine(CommentLine(header_comment));
  out_.WriteLine("# timestamp tx ty tz qx qy qz qw");
}

void TumTrajectoryWriter::Write(const StampedPose& pose) { out_.WriteLine(FormatTumLine(pose)); }

void TumTrajectoryWriter::Write(int origin_id, const StampedPose& pose) {
  const std::string marker = marker_.Next(origin_id);
  if (!marker.empty()) out_.WriteLine(marker.substr(0, marker.size() - 1));
  Write(pose);
}

void TumTrajectoryWriter::WriteComment(const std::string& text) { out_.WriteLine(CommentLine(text)); }

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  TumTrajectoryWriter writer(path);
  for (const auto& p : trajectory) writer.Write(p);
}

}  // namespace mmvo
