#include "io/text_lines.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"

namespace mmvo {

void ForEachDataLine(const std::string& path, int skip_lines, const std::function<void(const DataLine&)>& fn) {
  // A directory opens and reads as empty, /dev/zero never ends: refused before reading.
  const std::string kind = NotARegularFile(path);
  if (!kind.empty()) throw IoError(path, 0, kind);
  std::ifstream in(path);
  if (!in) throw IoError(path, 0, "cannot open file (missing or unreadable)");
  std::string text;
  DataLine line;
  line.path = &path;
  while (std::getline(in, text)) {
    ++line.number;
    if (line.number <= skip_lines) continue;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    for (char& c : text) {
      if (c == ',' || c == '\t') c = ' ';
    }
    line.fields.clear();
    std::istringstream is(text);
    std::string f;
    while (is >> f) line.fields.push_back(f);
    fn(line);
  }
}

double ParseNumber(const DataLine& line, size_t index) {
  const std::string& s = line.fields.at(index);
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(x)) {
    throw IoError(*line.path, line.number, "field " + std::to_string(index + 1) + " '" + s + "' is not a number");
  }
  return x;
}

std::vector<double> ParseNumbers(const DataLine& line, size_t count, bool allow_extra) {
  if (line.fields.size() < count || (!allow_extra && line.fields.size() != count)) {
    throw IoError(*line.path, line.number,
                  "expected " + std::to_string(count) + " fields, found " + std::to_string(line.fields.size()));
  }
  std::vector<double> out(count);
  for (size_t i = 0; i < count; ++i) out[i] = ParseNumber(line, i);
  return out;
}

}  // namespace mmvo

namespace mmvo {

void CheckTimestamp(const DataLine& line, size_t index, double t) {
  if (t >= kMinTimestamp_s && t <= kMaxTimestamp_s) return;
  throw IoError(*line.path, line.number,
                "timestamp '" + line.fields.at(index) +
                    "' is outside the plausible range [0, 1e10] s (a corrupt "
                    "field, or a unit declared wrong)");
}

}  // namespace mmvo
