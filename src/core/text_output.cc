#include "mmvo/core/text_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "mmvo/core/error.h"

namespace mmvo {

namespace fs = std::filesystem;

std::string StrPrintf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  char small[256];
  const int n = std::vsnprintf(small, sizeof(small), format, args);
  va_end(args);
  std::string out;
  if (n < 0) {
    out = "";
  } else if (static_cast<size_t>(n) < sizeof(small)) {
    out.assign(small, static_cast<size_t>(n));
  } else {
    std::vector<char> big(static_cast<size_t>(n) + 1);
    std::vsnprintf(big.data(), big.size(), format, copy);
    out.assign(big.data(), static_cast<size_t>(n));
  }
  va_end(copy);
  return out;
}

TextFileOutput::TextFileOutput(const std::string& path) : path_(path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status)) throw IoError(path, 0, "cannot write: it is a directory");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    out_.open(path);  // a device or pipe: no temporary beside it
    if (!out_) throw IoError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
    return;
  }
  // A unique name beside the target (same file system, so the rename is atomic; never a user's file).
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw IoError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
  ::close(fd);
  tmp_ = name.data();
  out_.open(tmp_, std::ios::trunc);
  if (!out_) {
    const int err = errno;
    std::remove(tmp_.c_str());
    throw IoError(path, 0, std::string("cannot open for writing: ") + std::strerror(err));
  }
}

TextFileOutput::~TextFileOutput() {
  if (!tmp_.empty() && !done_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void TextFileOutput::Write(const std::string& text) {
  if (done_) throw IoError(path_, 0, "written twice (internal error)");
  out_ << text;
  out_.flush();
  if (!out_) throw IoError(path_, 0, "write failed (disk full?); the file was left as it was");
  out_.close();
  if (!tmp_.empty()) {
    // The temporary was created 0600; a report is as readable as any other file the tool writes.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmp_.c_str(), 0666 & ~mask);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      throw IoError(path_, 0, "cannot rename " + tmp_ + " onto it: " + std::strerror(errno));
    }
  }
  done_ = true;
}

void WriteTextFile(const std::string& path, const std::string& text) { TextFileOutput(path).Write(text); }

LineFileOutput::LineFileOutput(const std::string& path, const std::string& what)
    : path_(path), what_(what), out_(path) {
  if (!out_) throw IoError(path, 0, "cannot open " + what + " for writing: " + std::strerror(errno));
}

void LineFileOutput::WriteLine(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) Failed();
  complete_ += static_cast<std::streamoff>(line.size() + 1);
  ++lines_;
}

void LineFileOutput::Failed() {
  const int err = errno;
  out_.close();
  std::string what = "write failed";
  if (err != 0) what += std::string(" (") + std::strerror(err) + ")";
  std::error_code ec;
  if (fs::is_regular_file(path_, ec)) {
    fs::resize_file(path_, static_cast<uintmax_t>(complete_), ec);
    what += ec ? "; the " + what_ + " ends in a cut line after " + std::to_string(lines_) + " complete lines"
               : "; the " + what_ + " was cut back to its " + std::to_string(lines_) + " complete lines";
  }
  throw IoError(path_, 0, what);
}

}  // namespace mmvo
