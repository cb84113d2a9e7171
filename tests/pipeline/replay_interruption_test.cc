// mmvo_replay (and mmvo_bench) stopped by SIGINT / SIGTERM in each mode loses nothing: it stops at a frame boundary,
// every output ends with a complete line, the JSON summary says "interrupted" with the counts so
// far, and the exit status is 128 + the signal. Outputs that cannot be written fail before the run
// (missing folder, a file where a folder should be, /dev/full) or, when the disk fills during the
// run (a file-size limit), with an error naming the file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

constexpr int kFrames = 150;

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

int Fields(const std::string& line, char sep) {
  if (line.empty()) return 0;
  int n = 1;
  for (const char c : line) n += c == sep ? 1 : 0;
  return n;
}

int PoseFields(const std::string& line) {
  std::stringstream ss(line);
  std::string f;
  int n = 0;
  while (ss >> f) ++n;
  return n;
}

// Starts `args` (stdout to /dev/null; stderr to `err` unless empty), sends `sig` once `ready()`
// holds, and returns the exit status (-1: not a normal exit, or no end within `limit`). `*sent`
// says whether the signal went out before the process ended.
int RunAndSignalWhen(std::vector<std::string> args, const std::string& err, int sig, const std::function<bool()>& ready,
                     std::chrono::seconds limit, bool* sent) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
    if (!err.empty()) {
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (e >= 0) ::dup2(e, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + limit;
  *sent = false;
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (!*sent && ready()) {
      kill(pid, sig);
      *sent = true;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << args[0] << " did not end";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// One synthetic TUM folder for the whole file (rendering is the slow part).
class ReplayInterruption : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sequence_ = new std::string(test::MakeTempDir("replay_interrupt_seq"));
    SyntheticOptions o;
    o.frames = kFrames;
    SyntheticSequence seq(o);
    WriteTumRgbd(seq, *sequence_);
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  void SetUp() override {
    binary_ = std::string(MMVO_BINARY_DIR) + "/apps/mmvo_replay";
    if (!std::filesystem::exists(binary_)) GTEST_SKIP() << "not built: " << binary_;
    out_ = test::MakeTempDir("replay_interrupt");
  }

  // Starts mmvo_replay with `extra` arguments, waits until `after_rows` CSV rows are written, sends
  // `sig`, and returns the exit status (-1: not a normal exit).
  int RunAndSignal(const std::vector<std::string>& extra, int sig, int after_rows) const {
    std::vector<std::string> args = {binary_,
                                     *sequence_,
                                     "--config",
                                     "orb",
                                     "--no-progress",
                                     "--log-level",
                                     "error",
                                     "--out",
                                     out_ + "/traj.txt",
                                     "--frames-report",
                                     out_ + "/frames.csv",
                                     "--json",
                                     out_ + "/stats.json",
                                     "--keyframes-out",
                                     out_ + "/kf.txt"};
    args.insert(args.end(), extra.begin(), extra.end());
    if (const char* n = std::getenv("MMVO_TEST_OPENCV_THREADS")) {  // as for the tests' own process
      args.push_back("--opencv-threads");
      args.push_back(n);
    }
    bool sent = false;
    const int code = RunAndSignalWhen(
        args, "", sig,
        [&] { return static_cast<int>(Lines(test::ReadFile(out_ + "/frames.csv")).size()) > after_rows; },
        std::chrono::seconds(120), &sent);
    EXPECT_TRUE(sent) << "the run ended before the signal could be sent";
    return code;
  }

  // Every output complete, the summary interrupted, and as many frames in each as were tracked.
  void ExpectCompleteOutputs() const {
    const std::string traj = test::ReadFile(out_ + "/traj.txt");
    ASSERT_FALSE(traj.empty());
    EXPECT_EQ(traj.back(), '\n') << "the trajectory ends inside a line";
    int poses = 0;
    for (const std::string& l : Lines(traj)) {
      if (l.empty() || l[0] == '#') continue;
      EXPECT_EQ(PoseFields(l), 8) << "incomplete pose line: " << l;
      ++poses;
    }
    const std::string csv = test::ReadFile(out_ + "/frames.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n') << "the per-frame report ends inside a line";
    const std::vector<std::string> rows = Lines(csv);
    ASSERT_GE(rows.size(), 2u);
    const int columns = Fields(rows[0], ',');
    int frames = 0, dropped = 0;  // real-time mode drops frames when the tracker is busy
    for (size_t i = 1; i < rows.size(); ++i) {
      EXPECT_EQ(Fields(rows[i], ','), columns) << "incomplete CSV row: " << rows[i];
      if (rows[i].find(",dropped,") != std::string::npos) {
        ++dropped;
      } else {
        ++frames;
      }
    }
    EXPECT_LT(frames + dropped, kFrames) << "the run was not interrupted";
    EXPECT_EQ(poses, frames) << "every tracked frame has its pose";
    const std::string json = test::ReadFile(out_ + "/stats.json");
    EXPECT_TRUE(Has(json, "\"interrupted\":true")) << json;
    EXPECT_TRUE(Has(json, "\"frames\":" + std::to_string(frames) + ",")) << json;
    EXPECT_TRUE(Has(json, "\"dropped_frames\":" + std::to_string(dropped) + ",")) << json;
    EXPECT_TRUE(Has(test::ReadFile(out_ + "/kf.txt"), "# origin 0")) << "keyframes written at the end";
  }

  static std::string* sequence_;
  std::string binary_, out_;
};

std::string* ReplayInterruption::sequence_ = nullptr;

TEST_F(ReplayInterruption, SigintInSequentialMode) {
  EXPECT_EQ(RunAndSignal({}, SIGINT, 20), 130);
  ExpectCompleteOutputs();
}

TEST_F(ReplayInterruption, SigtermInPipelinedMode) {
  EXPECT_EQ(RunAndSignal({"--pipelined"}, SIGTERM, 20), 143);
  ExpectCompleteOutputs();
}

TEST_F(ReplayInterruption, SigintInRealtimeMode) {
  EXPECT_EQ(RunAndSignal({"--realtime", "--read-ahead", "4"}, SIGINT, 20), 130);
  ExpectCompleteOutputs();
}

TEST_F(ReplayInterruption, StopFlagOfTheLibraryEndsTheRunAtAFrameBoundary) {
  auto reader = OpenSequence(*sequence_, DatasetOptions{}, 5000.0);
  Tracker tracker(LoadPipelineConfig("orb").tracker, SyntheticCamera());
  const std::atomic<bool> stop{true};
  ReplayOptions options;
  options.trajectory_path = out_ + "/traj.txt";
  options.json_path = out_ + "/stats.json";
  options.progress = false;
  options.stop = &stop;
  const ReplaySummary s = RunReplay(*reader, tracker, options);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.frames, 0);
  EXPECT_TRUE(Has(test::ReadFile(out_ + "/stats.json"), "\"interrupted\":true"));
}

// mmvo_bench (a soak's tool) stopped by a signal prints and writes what it measured, says so in its
// JSON and exits with 128 + the signal; it is signalled once its progress shows 30 frames.
TEST_F(ReplayInterruption, BenchStopsAtAFrameAndWritesWhatItMeasured) {
  const std::string bench = std::string(MMVO_BINARY_DIR) + "/apps/mmvo_bench";
  if (!std::filesystem::exists(bench)) GTEST_SKIP() << "not built: " << bench;
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    // Files of their own per signal: the parent must not read the first run's progress.
    const std::string json = out_ + "/bench" + std::to_string(sig) + ".json",
                      err = out_ + "/bench" + std::to_string(sig) + ".err";
    std::vector<std::string> args = {
        bench, *sequence_,    "--config", "orb",    "--frames", std::to_string(kFrames), "--warmup",
        "0",   "--rss-every", "10",       "--json", json,       "--log-level",           "error"};
    bool sent = false;
    // Progress lines (not a terminal): "[bench] 30/150 frames ...", one per tenth of the run.
    const int code = RunAndSignalWhen(
        args, err, sig, [&] { return Has(test::ReadFile(err), "[bench] 30/"); }, std::chrono::seconds(300), &sent);
    ASSERT_TRUE(sent) << "the run ended before the signal could be sent";
    EXPECT_EQ(code, 128 + sig) << test::ReadFile(err);
    const std::string text = test::ReadFile(json);
    EXPECT_TRUE(Has(text, "\"interrupted\":true")) << text;
    const size_t at = text.find("\"frames\":");
    ASSERT_NE(at, std::string::npos) << text;
    const int frames = std::atoi(text.c_str() + at + 9);
    EXPECT_GE(frames, 30);
    EXPECT_LT(frames, kFrames);
    EXPECT_TRUE(Has(text, "\"samples\":")) << "the memory samples up to the stop";
    EXPECT_TRUE(Has(test::ReadFile(err), "interrupted by signal " + std::to_string(sig)));
  }
}

// Runs mmvo_replay through bash (for ulimit), returns exit status and stderr; `command` ends with
// mmvo_replay's arguments.
std::pair<int, std::string> Exec(std::string command, const std::string& dir) {
  const std::string err = dir + "/stderr.txt";
  if (const char* n = std::getenv("MMVO_TEST_OPENCV_THREADS")) command += std::string(" --opencv-threads ") + n;
  const int status = std::system(("bash -c '" + command + "' >/dev/null 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::ReadFile(err)};
}

TEST_F(ReplayInterruption, UnwritableOutputsFailBeforeTheFirstFrame) {
  const std::string base = binary_ + " " + *sequence_ + " --config orb --no-progress --out " + out_ + "/traj.txt";
  test::WriteFile(out_ + "/a_file", "x");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--json", out_ + "/missing/stats.json"},
      {"--json", out_ + "/a_file/stats.json"},
      {"--keyframes-out", out_ + "/missing/kf.txt"},
      {"--frames-report", out_ + "/missing/frames.csv"},
      {"--frames-report", "/dev/full"},
      {"--json", "/dev/full"},  // the summary is written last; it fails before the run starts only
                                // if opening it does, so this one fails at the end (still named)
  };
  for (const auto& [flag, path] : cases) {
    SCOPED_TRACE(flag + " " + path);
    std::filesystem::remove(out_ + "/traj.txt");
    const auto [code, err] = Exec(base + " " + flag + " " + path, out_);
    EXPECT_EQ(code, 2) << err;
    EXPECT_TRUE(Has(err, path)) << err;
    if (flag != "--json" || path != "/dev/full") {
      // Nothing was tracked: the trajectory holds at most its header.
      int poses = 0;
      for (const std::string& l : Lines(test::ReadFile(out_ + "/traj.txt"))) poses += !l.empty() && l[0] != '#';
      EXPECT_EQ(poses, 0);
    }
  }
  const auto [code, err] =
      Exec(binary_ + " " + *sequence_ + " --config orb --no-progress --out " + out_ + "/missing/traj.txt", out_);
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(Has(err, out_ + "/missing/traj.txt")) << err;
  EXPECT_TRUE(Has(err, "No such file or directory")) << err;
}

TEST_F(ReplayInterruption, DiskFullDuringTheRunIsANamedError) {
  // 8 KiB per file: the per-frame report (~120 bytes a frame) fills up after about 60 frames.
  const auto [code, err] = Exec("ulimit -f 8; trap \"\" XFSZ; exec " + binary_ + " " + *sequence_ +
                                    " --config orb --no-progress --out " + out_ + "/traj.txt",
                                out_);
  EXPECT_EQ(code, 2) << err;
  EXPECT_TRUE(Has(err, out_ + "/traj.frames.csv: write failed")) << err;
}

}  // namespace
}  // namespace mmvo
