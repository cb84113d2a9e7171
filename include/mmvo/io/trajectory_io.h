// TUM trajectory format: one pose per line, `timestamp tx ty tz qx qy qz qw` (camera-to-world,
// metres, seconds); '#' starts a comment line; blank lines are ignored.
#pragma once

#include <fstream>
#include <string>

#include "mmvo/core/pose.h"
#include "mmvo/core/text_output.h"

namespace mmvo {

struct TrajectoryReadOptions {
  int skip_header_lines = 0;       // lines to skip unconditionally at the top (IndoorMCD gt.txt: 2)
  bool require_increasing = true;  // non-increasing timestamps are an error
};

// Reads a TUM-format trajectory. Throws IoError naming the file and line for a missing file, a line
// with the wrong number of fields, a non-numeric field, a zero quaternion or a timestamp that does
// not increase. A quaternion whose norm is off 1 by more than 1 % is normalised with a warning
// naming the file and its first such line (rounding in the file's decimals stays below that).
Trajectory ReadTumTrajectory(const std::string& path, const TrajectoryReadOptions& options = {});

// The `# origin N` line MMVO's trajectories carry before each coordinate origin's first pose: Next()
// gives it (with its newline) when `origin_id` differs from the last one asked about, else "".
class OriginMarker {
 public:
  std::string Next(int origin_id) {
    if (origin_id == origin_id_) return "";
    origin_id_ = origin_id;
    return "# origin " + std::to_string(origin_id) + "\n";
  }

 private:
  int origin_id_ = -1;
};

// Writes poses line by line, flushing each so that an interrupted run keeps what it has; a failed
// write (a full disk) cuts the file back to its last complete line (LineFileOutput).
class TumTrajectoryWriter {
 public:
  // `header_comment`: one comment line (newlines in it are replaced by spaces).
  explicit TumTrajectoryWriter(const std::string& path, const std::string& header_comment = "");
  void Write(const StampedPose& pose);
  // Writes the pose of a frame of coordinate origin `origin_id` (>= 0), preceded by `# origin N`
  // when the previous pose written this way had another origin: the form of MMVO's trajectories.
  void Write(int origin_id, const StampedPose& pose);
  // Writes `# <text>` (one line; newlines in `text` are replaced by spaces).
  void WriteComment(const std::string& text);
  const std::string& path() const { return out_.path(); }

 private:
  LineFileOutput out_;
  OriginMarker marker_;  // of the poses written with their origin
};

// Writes a whole trajectory at once (same format).
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);

// Formats one pose as a TUM line (no newline).
std::string FormatTumLine(const StampedPose& pose);

}  // namespace mmvo
