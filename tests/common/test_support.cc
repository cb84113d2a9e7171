#include "common/test_support.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

namespace fs = std::filesystem;

namespace mmvo::test {

namespace {

// MMVO_TEST_OPENCV_THREADS=N sets OpenCV's worker threads before any test (0: OpenCV runs serially).
// ThreadSanitizer runs use 0: OpenCV's pool (TBB) is not instrumented, so TSan would report its
// hand-offs as races; with it off, TSan checks MMVO's own threads (replay modes, bundle adjustment).
const bool kOpenCvThreadsSet = [] {
  if (const char* n = std::getenv("MMVO_TEST_OPENCV_THREADS")) cv::setNumThreads(std::atoi(n));
  return true;
}();

}  // namespace

std::string SourceDir() { return MMVO_SOURCE_DIR; }

std::string SharedDataDir() {
  const fs::path p = fs::path(MMVO_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::exists(p) ? fs::canonical(p).string() : std::string();
}

std::string MakeTempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const fs::path dir = fs::path(MMVO_BINARY_DIR) / "tmp" /
                       (tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mmvo::test
