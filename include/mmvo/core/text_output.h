// Report files: written whole (summaries, evaluation results, keyframes) or line by line as a run
// goes (trajectories, per-frame reports). JSON itself is nlohmann::json's (nlohmann-json3-dev),
// inside the library. Every failure is an IoError naming the path and the system's reason.
#pragma once

#include <fstream>
#include <string>

namespace mmvo {

// printf into a string as long as the result is: a fixed buffer would cut a line whose numbers are
// absurd (a stamp of 1e300 prints as 301 digits).
std::string StrPrintf(const char* format, ...) __attribute__((format(printf, 1, 2)));

// A file written whole once its content is known: a temporary beside `path` is created when this
// is constructed (so that a path that cannot be written fails before the work whose result it will
// hold) and renamed onto `path` by Write. A run that fails before Write, or a Write that fails,
// leaves `path` as it was, never a 0-byte or half file; the destructor removes the temporary.
// A path that exists and is not a regular file (a device, a pipe) is written directly.
class TextFileOutput {
 public:
  explicit TextFileOutput(const std::string& path);
  ~TextFileOutput();
  TextFileOutput(const TextFileOutput&) = delete;
  TextFileOutput& operator=(const TextFileOutput&) = delete;
  // Writes `text` and puts it in place; once only.
  void Write(const std::string& text);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;  // "" when writing directly
  std::ofstream out_;
  bool done_ = false;
};

// Writes `text` to `path` the same way (TextFileOutput, then Write).
void WriteTextFile(const std::string& path, const std::string& text);

// A text file written line by line, each line flushed as it is written, so that an interrupted run
// keeps what it has. A write that fails (a full disk) cuts the file back to its last complete line
// before the IoError, which says how many lines it holds; the file never ends in half a line.
class LineFileOutput {
 public:
  // `what` names the file in messages ("trajectory file", "per-frame report").
  LineFileOutput(const std::string& path, const std::string& what);
  void WriteLine(const std::string& line);  // `line` without its newline
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Failed();

  std::string path_, what_;
  std::ofstream out_;
  std::streamoff complete_ = 0;  // bytes of complete lines
  long lines_ = 0;
};

}  // namespace mmvo
