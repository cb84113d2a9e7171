// Internal helpers for whitespace-separated text files with '#' comments (TUM lists, ground
// truth, IMU files). Errors name the file and 1-based line.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace mmvo {

struct DataLine {
  const std::string* path = nullptr;
  int number = 0;                   // 1-based line number
  std::vector<std::string> fields;  // whitespace (or comma) separated
};

// Calls `fn` for each non-empty, non-comment line after `skip_lines` header lines.
// Throws IoError when the file cannot be opened.
void ForEachDataLine(const std::string& path, int skip_lines, const std::function<void(const DataLine&)>& fn);

// Parses the first `count` fields as numbers (extra fields are an error unless `allow_extra`).
std::vector<double> ParseNumbers(const DataLine& line, size_t count, bool allow_extra = false);

// Parses one field as a finite number; throws IoError naming file and line.
double ParseNumber(const DataLine& line, size_t index);

// The range a timestamp [s] of a recording may take: Unix time up to the year 2286 (or time since
// a device's start). Beyond it a stamp is a corrupt field or a unit declared wrong (ns read as s).
constexpr double kMinTimestamp_s = 0.0;
constexpr double kMaxTimestamp_s = 1e10;

// Throws IoError naming file and line when the timestamp `t` of field `index` is outside
// [kMinTimestamp_s, kMaxTimestamp_s].
void CheckTimestamp(const DataLine& line, size_t index, double t);

}  // namespace mmvo
