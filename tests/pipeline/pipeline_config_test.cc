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

std::string OverrideError(const std::vector<std::string>& assignments) {
  PipelineConfig c = LoadPipelineConfig("full");
  try {
    ApplyConfigOverrides(assignments, &c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PipelineConfigOverrides, DottedKeysWithYamlValues) {
  PipelineConfig c = LoadPipelineConfig("full");
  ApplyConfigOverrides(
      {"tracker.cme.mode=sequential", "tracker.features.detectors=[orb, gftt]", "tracker.pnp.max_reprojection_px=2.5",
       "tracker.scoring.fef2.approximate_gftt_sizes=true", "name=full_variant"},
      &c);
  EXPECT_EQ(c.tracker.cme.mode, "sequential");
  EXPECT_EQ(c.tracker.features.detectors, (std::vector<std::string>{"orb", "gftt"}));
  EXPECT_EQ(c.tracker.pnp.max_reprojection_px, 2.5);
  EXPECT_TRUE(c.tracker.scoring.fef2.approximate_gftt_sizes);
  EXPECT_EQ(c.name, "full_variant");
  // Everything not named keeps the file's value.
  EXPECT_EQ(c.tracker.cme.line_weight, LoadPipelineConfig("full").tracker.cme.line_weight);
}

TEST(PipelineConfigOverrides, ErrorsNameTheAssignmentAndTheKey) {
  EXPECT_NE(OverrideError({"tracker.cme.mode"}).find("--set tracker.cme.mode: expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(OverrideError({"=3"}).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(OverrideError({"tracker..pnp=3"}).find("not a dotted key path"), std::string::npos);
  const std::string unknown = OverrideError({"tracker.cme.moed=joint"});
  EXPECT_NE(unknown.find("--set tracker.cme.moed=joint"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("tracker.cme.moed"), std::string::npos) << unknown;
  const std::string range = OverrideError({"tracker.pnp.max_reprojection_px=-1"});
  EXPECT_NE(range.find("tracker.pnp.max_reprojection_px"), std::string::npos) << range;
  const std::string choice = OverrideError({"tracker.cme.mode=parallel"});
  EXPECT_NE(choice.find("tracker.cme.mode"), std::string::npos) << choice;
  EXPECT_NE(OverrideError({"tracker.keyframe.selector=magic"}).find("unknown selector 'magic'"), std::string::npos);
  EXPECT_EQ(OverrideError({}), "");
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
