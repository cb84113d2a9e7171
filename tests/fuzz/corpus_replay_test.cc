// The fuzz targets over their seed corpora and every past finding (tests/fuzz/regressions/<target>/),
// in the normal suite: a finding once fixed stays fixed, in every build, without clang or libFuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace mmvo::fuzz {
namespace {

std::vector<std::string> FilesIn(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file()) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class CorpusReplay : public ::testing::TestWithParam<FuzzTarget> {};

TEST_P(CorpusReplay, SeedsAndPastFindingsRunClean) {
  const FuzzTarget& t = GetParam();
  const std::filesystem::path root = std::filesystem::path(MMVO_SOURCE_DIR) / "tests" / "fuzz";
  const std::vector<std::string> seeds = FilesIn(root / "corpus" / t.name);
  EXPECT_GE(seeds.size(), 3u) << "target " << t.name << " needs a seed corpus in corpus/" << t.name;
  std::vector<std::string> inputs = seeds;
  for (const std::string& f : FilesIn(root / "regressions" / t.name)) inputs.push_back(f);
  for (const std::string& f : inputs) {
    SCOPED_TRACE(f);
    const std::string data = Bytes(f);
    EXPECT_EQ(t.run(reinterpret_cast<const uint8_t*>(data.data()), data.size()), 0);
  }
  // The empty input and a few degenerate ones, which every parser must survive.
  for (const std::string& d : {std::string(), std::string("\n"), std::string(1, '\0'), std::string(4096, '#')}) {
    EXPECT_EQ(t.run(reinterpret_cast<const uint8_t*>(d.data()), d.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, CorpusReplay, ::testing::ValuesIn(AllTargets()),
                         [](const ::testing::TestParamInfo<FuzzTarget>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mmvo::fuzz
