#include "mmvo/pipeline/pipeline_config.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

std::string ErrorOf(const std::string& yaml) {
  const std::string path = test::MakeTempDir("pipeline-config") + "/bad.yaml";
  test::WriteFile(path, yaml);
  try {
    LoadPipelineConfig(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PipelineConfig, EveryShippedConfigurationLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourceDir() + "/config")) {
    if (entry.path().extension() != ".yaml") continue;
    const PipelineConfig c = LoadPipelineConfig(entry.path().string());
    EXPECT_EQ(c.name, entry.path().stem().string()) << entry.path();
    EXPECT_FALSE(c.description.empty()) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 1);
}

TEST(PipelineConfig, ByNameFromTheConfigFolder) {
  const PipelineConfig c = LoadPipelineConfig("orb");
  EXPECT_EQ(c.tracker.features.detectors, std::vector<std::string>{"orb"});
  EXPECT_EQ(c.tracker.features.orb.max_features, 500);
  EXPECT_EQ(c.dataset.max_association_diff_s, 0.02);
}

TEST(PipelineConfig, UnknownNameListsAvailable) {
  try {
    LoadPipelineConfig("nonexistent_config");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown configuration 'nonexistent_config'"), std::string::npos) << what;
    EXPECT_NE(what.find("orb"), std::string::npos) << what;
  }
  EXPECT_THROW(LoadPipelineConfig("/no/such/file.yaml"), IoError);
}

TEST(PipelineConfig, ErrorsNameFileAndKey) {
  std::string e = ErrorOf("tracker:\n  pnp:\n    max_iterations: 0\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("tracker.pnp.max_iterations: must be >= 1"), std::string::npos) << e;
  e = ErrorOf("tracker:\n  keyframe:\n    simple:\n      min_inlier_ratio: 2\n");
  EXPECT_NE(e.find("tracker.keyframe.simple.min_inlier_ratio"), std::string::npos) << e;
  e = ErrorOf("tracker:\n  pnp:\n    iterations: 10\n");
  EXPECT_NE(e.find("unknown key 'tracker.pnp.iterations'"), std::string::npos) << e;
  e = ErrorOf("tracker:\n  features:\n    detectors: [sift]\n");
  EXPECT_NE(e.find("unknown detector 'sift'"), std::string::npos) << e;
  EXPECT_NE(e.find("registered: orb"), std::string::npos) << e;
  e = ErrorOf("tracker:\n  scoring:\n    method: fef3\n");
  EXPECT_NE(e.find("tracker.scoring.method: unknown scorer 'fef3'; registered: "), std::string::npos) << e;
  e = ErrorOf("tracker:\n  depth:\n    min_depth_m: 5\n    max_depth_m: 4\n");
  EXPECT_NE(e.find("min_depth_m must be < max_depth_m"), std::string::npos) << e;
  e = ErrorOf("");  // an empty file is not silently the default configuration
  EXPECT_NE(e.find("name: missing"), std::string::npos) << e;
  EXPECT_NE(e.find(".yaml"), std::string::npos) << e;
  e = ErrorOf("dataset:\n  on_corrupt_frame: ignore\n");
  EXPECT_NE(e.find("dataset.on_corrupt_frame"), std::string::npos) << e;
}

TEST(PipelineConfig, DumpRoundTrips) {
  PipelineConfig c = LoadPipelineConfig("orb");
  c.tracker.pnp.max_reprojection_px = 2.25;
  const std::string path = test::MakeTempDir("pipeline-config") + "/dump.yaml";
  test::WriteFile(path, DumpPipelineConfig(c));
  const PipelineConfig back = LoadPipelineConfig(path);
  EXPECT_EQ(back.tracker.pnp.max_reprojection_px, 2.25);
  EXPECT_EQ(back.tracker.matcher.method, c.tracker.matcher.method);
}

}  // namespace
}  // namespace mmvo
