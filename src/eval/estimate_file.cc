#include "mmvo/eval/estimate_file.h"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "io/text_lines.h"
#include "mmvo/core/error.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

struct Marker {
  int line = 0;
  int origin_id = 0;
};

// Finds the `# origin <id>` comment lines. Data lines are left to
// ForEachDataLine/ReadTumTrajectory.
std::vector<Marker> ScanOriginMarkers(const std::string& path, int skip_header_lines) {
  std::ifstream in(path);
  if (!in) throw IoError(path, 0, "cannot open file (missing or unreadable)");
  std::vector<Marker> markers;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (number <= skip_header_lines) continue;
    const size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] != '#') continue;
    std::istringstream is(text.substr(first + 1));
    std::string word, id, extra;
    if (!(is >> word) || word != "origin") continue;
    is >> id;
    char* end = nullptr;
    const long value = std::strtol(id.c_str(), &end, 10);
    if (id.empty() || *end != '\0' || (is >> extra)) {
      throw IoError(path, number, "origin marker must read '# origin <integer id>'");
    }
    markers.push_back({number, static_cast<int>(value)});
  }
  return markers;
}

}  // namespace

EstimateTrajectory SingleOrigin(Trajectory poses) {
  EstimateTrajectory out;
  out.poses = std::move(poses);
  if (!out.poses.empty()) out.origins.push_back({0, 0, static_cast<int>(out.poses.size())});
  return out;
}

EstimateTrajectory ReadEstimateTrajectory(const std::string& path, int skip_header_lines) {
  const std::vector<Marker> markers = ScanOriginMarkers(path, skip_header_lines);
  TrajectoryReadOptions read_options;
  read_options.skip_header_lines = skip_header_lines;
  Trajectory poses = ReadTumTrajectory(path, read_options);
  if (markers.empty()) return SingleOrigin(std::move(poses));

  std::vector<int> pose_lines;
  ForEachDataLine(path, skip_header_lines, [&](const DataLine& line) { pose_lines.push_back(line.number); });
  if (pose_lines.size() != poses.size()) throw IoError(path, 0, "file changed while it was read");

  EstimateTrajectory out;
  out.poses = std::move(poses);
  out.has_markers = true;
  std::set<int> used_ids;  // ids of the segments already closed
  OriginSegment current{0, 0, 0};
  const int n = static_cast<int>(pose_lines.size());
  size_t m = 0;
  for (int k = 0; k < n; ++k) {
    for (; m < markers.size() && markers[m].line < pose_lines[k]; ++m) {
      if (current.size() > 0) {
        out.origins.push_back(current);
        used_ids.insert(current.origin_id);
      }
      if (used_ids.count(markers[m].origin_id)) {
        throw IoError(path, markers[m].line,
                      "origin " + std::to_string(markers[m].origin_id) +
                          " already named an earlier segment (poses before the first marker are origin 0)");
      }
      current = {markers[m].origin_id, k, k};
    }
    current.end = k + 1;
  }
  if (current.size() > 0) out.origins.push_back(current);
  return out;
}

}  // namespace mmvo
