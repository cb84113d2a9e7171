// Outputs that never end half written: the temporary-and-rename file, the line file cut back to
// its last complete line, and formatting without fixed buffers.
#include "mmvo/core/text_output.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <string>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

TEST(StrPrintf, AbsurdNumbersAreNotCut) {
  const std::string s = StrPrintf("%.6f %d", 1e300, 7);
  EXPECT_GT(s.size(), 300u);
  EXPECT_EQ(s.substr(s.size() - 2), " 7");
}

TEST(TextFileOutput, AFailedRunLeavesTheOldFileAndNoTemporary) {
  const std::string dir = test::MakeTempDir("text_output");
  const std::string path = dir + "/summary.json";
  test::WriteFile(path, "good\n");
  {
    TextFileOutput out(path);  // opened, never written: the run failed
    EXPECT_EQ(test::ReadFile(path), "good\n");
  }
  EXPECT_EQ(test::ReadFile(path), "good\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
  TextFileOutput out(path);
  out.Write("new\n");
  EXPECT_EQ(test::ReadFile(path), "new\n");
  EXPECT_THROW(TextFileOutput{dir}, IoError);  // a directory
  TextFileOutput dev("/dev/null");             // written directly
  dev.Write("x");
}

TEST(LineFileOutput, AFailedWriteCutsTheFileBackToItsLastCompleteLine) {
  const std::string dir = test::MakeTempDir("text_output");
  const std::string path = dir + "/traj.txt";
  // The file size limit stands in for a full disk (EFBIG instead of ENOSPC).
  struct rlimit old {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  std::string message;
  {
    LineFileOutput out(path, "trajectory file");
    out.WriteLine("0123456789");  // 11 bytes
    struct rlimit small = old;
    small.rlim_cur = 16;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    try {
      out.WriteLine("0123456789");  // would end at byte 22: cut at 16, then back to 11
    } catch (const IoError& e) {
      message = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &old);
  }
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(message.find("write failed"), std::string::npos) << message;
  EXPECT_NE(message.find("cut back to its 1 complete lines"), std::string::npos) << message;
  EXPECT_EQ(test::ReadFile(path), "0123456789\n");
}

}  // namespace
}  // namespace mmvo
