// Runs the mmvo_eval binary: exit codes and messages of the command-line tool.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/test_support.h"
#include "eval/eval_test_util.h"

namespace mmvo {
namespace {

struct RunResult {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) { return test::ReadFile(path); }

class MmvoEvalApp : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = std::string(MMVO_BINARY_DIR) + "/apps/mmvo_eval";
    if (!std::filesystem::exists(binary_)) GTEST_SKIP() << "not built: " << binary_;
    dir_ = test::MakeTempDir("mmvo_eval_app");
    Trajectory gt, est;
    for (int k = 0; k <= 300; ++k) gt.push_back({0.01 * k, test::Trans(0.003 * k, 0.001 * k, 0)});
    for (int f = 0; f <= 90; ++f) est.push_back({f / 30.0 + 0.001, test::Trans(0.0105 * f, f / 300.0, 0)});
    test::WriteFile(dir_ + "/gt.txt", test::TumText(gt));
    test::WriteFile(dir_ + "/est.txt", test::TumText(est, {{0, 0}, {45, 1}}));
  }

  RunResult Exec(const std::string& args) const {
    const std::string out = dir_ + "/stdout.txt", err = dir_ + "/stderr.txt";
    const int status = std::system((binary_ + " " + args + " >" + out + " 2>" + err).c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  std::string binary_, dir_;
};

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(MmvoEvalApp, SucceedsAndWritesJsonAndPlot) {
  const RunResult r = Exec(dir_ + "/gt.txt " + dir_ + "/est.txt --delta 30f --rpe-convention tum-script --align sim3 " +
                           "--json " + dir_ + "/r.json --plot " + dir_ + "/r.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "Trajectory evaluation")) << r.out;
  EXPECT_TRUE(Has(r.out, "2 origins")) << r.out;
  const std::string json = Slurp(dir_ + "/r.json");
  EXPECT_TRUE(Has(json, "\"rpe_convention\":\"tum-script\"")) << json;
  EXPECT_TRUE(Has(json, "\"alignment\":\"sim3\"")) << json;
  EXPECT_TRUE(Has(json, "\"rpe_pairs\":31")) << json;  // (45 - 30) + (46 - 30)
  EXPECT_TRUE(std::filesystem::file_size(dir_ + "/r.png") > 1000);
}

TEST_F(MmvoEvalApp, ErrorsExitWithCodeTwoAndSayWhat) {
  const std::string gt = dir_ + "/gt.txt", est = dir_ + "/est.txt";
  struct Case {
    std::string args, expected;
  };
  test::WriteFile(dir_ + "/bad.txt", "# x\n1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n");
  Trajectory late;
  for (int f = 0; f < 30; ++f) late.push_back({500.0 + f / 30.0, Isometry3::Identity()});
  test::WriteFile(dir_ + "/late.txt", test::TumText(late));
  const std::vector<Case> cases = {
      {dir_ + "/missing.txt " + est, "missing.txt: cannot open file"},
      {gt + " " + dir_ + "/bad.txt", "bad.txt:3: field 4 'zero' is not a number"},
      {gt + " " + est + " --delta 3x", "--delta: RPE delta '3x' is not valid"},
      {gt + " " + est + " --rpe-convention tum", "--rpe-convention: unknown RPE convention 'tum'"},
      {gt + " " + est + " --align affine", "--align: unknown alignment 'affine'"},
      {gt + " " + est + " --max-diff -1", "--max-diff: must be a number in [1e-06, 10], got '-1'"},
      {gt + " " + est + " --gt-header-lines two", "--gt-header-lines: 'two' is not a non-negative integer"},
      {gt + " " + est + " --frobnicate 1", "not expected: 1 --frobnicate"},
      {gt + " " + est + " --json", "--json: 1 required TEXT missing"},
      {gt, "EST is required"},
      {gt + " " + dir_ + "/late.txt", "no estimate pose has a ground-truth stamp within 0.02 s"},
      {gt + " " + est + " --sequence " + dir_ + "/nowhere", "nowhere"},
      {gt + " " + est + " --sequence " + dir_ + " --rgb-list x", "--sequence excludes --rgb-list"},
  };
  for (const Case& c : cases) {
    const RunResult r = Exec(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_TRUE(Has(r.err, c.expected)) << c.args << "\n stderr: " << r.err;
    EXPECT_TRUE(Has(r.err, "mmvo_eval: ")) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(MmvoEvalApp, TheAteIsPrintedWhenTheRpeHasNoPair) {
  const RunResult r = Exec(dir_ + "/gt.txt " + dir_ + "/est.txt --delta 2s");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "ATE se3")) << r.out;
  EXPECT_TRUE(Has(r.out, "no pair: RPE delta 2s is longer than the trajectory")) << r.out;
  EXPECT_TRUE(Has(r.err, "RPE delta 2s is longer than the trajectory")) << r.err;
}

TEST_F(MmvoEvalApp, AnOutputThatIsAnInputIsRefusedAndNothingIsWritten) {
  const std::string gt = dir_ + "/gt.txt", est = dir_ + "/est.txt";
  const std::string before = test::ReadFile(gt);
  for (const std::string& out : {gt, dir_ + "/./x/../gt.txt"}) {
    const RunResult r = Exec(gt + " " + est + " --json " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(Has(r.err, "is the ground truth")) << r.err;
  }
  const RunResult both = Exec(gt + " " + est + " --json " + dir_ + "/r.json --plot " + dir_ + "/r.json");
  EXPECT_EQ(both.code, 2);
  EXPECT_TRUE(Has(both.err, "are the same file")) << both.err;
  EXPECT_EQ(test::ReadFile(gt), before);
}

TEST_F(MmvoEvalApp, HelpExitsZero) {
  const RunResult r = Exec("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(Has(r.out, "usage: mmvo_eval GT EST")) << r.out;
}

}  // namespace
}  // namespace mmvo
