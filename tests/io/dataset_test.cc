#include "mmvo/io/dataset.h"

#include <gtest/gtest.h>

#include "io/sequence_fixture.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::MessageOf;
using Pairs = std::vector<std::pair<size_t, size_t>>;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(AssociateTimestamps, GreedyBySmallestDifferenceOneToOne) {
  // a1-b0 (0.012) beats a0-b0 (0.018); a0 then has nothing left within 0.02.
  EXPECT_EQ(AssociateTimestamps({0.0, 0.03}, {0.018, 0.05}, 0.02), (Pairs{{1, 0}}));
  // Two colour stamps near one depth stamp: only the closer one gets it.
  EXPECT_EQ(AssociateTimestamps({0.0, 0.01}, {0.004}, 0.02), (Pairs{{0, 0}}));
  // The bound is inclusive (0.25 is exact in binary).
  EXPECT_EQ(AssociateTimestamps({1.0}, {1.25}, 0.25), (Pairs{{0, 0}}));
  EXPECT_EQ(AssociateTimestamps({1.0}, {1.25}, 0.2), Pairs{});
  // Output sorted by the first index even though pairs are chosen by difference.
  EXPECT_EQ(AssociateTimestamps({0.0, 1.0, 2.0}, {0.015, 1.001, 2.01}, 0.02), (Pairs{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(AssociateTimestamps({}, {1.0}, 0.02), Pairs{});
  EXPECT_THROW(AssociateTimestamps({2.0, 1.0}, {1.0}, 0.02), InvalidInput);
}

TEST(DatasetOptions, YamlKeysDefaultsAndChecks) {
  DatasetOptions o;
  EXPECT_EQ(o.format, "auto");
  EXPECT_DOUBLE_EQ(o.max_association_diff_s, 0.02);
  EXPECT_EQ(o.indoormcd_gt_header_lines, 2);
  ApplyYamlText(
      "format: indoormcd\nmax_association_diff_s: 0.03\nindoormcd_camera: left\n"
      "on_corrupt_frame: stop\nindoormcd_depth_dir: aligned_depth\n",
      "d.yaml", VisitOf(&o));
  o.Validate();
  EXPECT_EQ(o.format, "indoormcd");
  EXPECT_DOUBLE_EQ(o.max_association_diff_s, 0.03);
  EXPECT_EQ(o.indoormcd_camera, "left");
  EXPECT_EQ(o.on_corrupt_frame, "stop");
  EXPECT_EQ(o.indoormcd_depth_dir, "aligned_depth");
  const std::string dump = DumpYaml(VisitOf(&o));
  EXPECT_TRUE(Contains(dump, "indoormcd_gt_header_lines: 2")) << dump;
  EXPECT_TRUE(Contains(dump, "indoormcd_gt_file: gt.txt")) << dump;

  DatasetOptions bad;
  std::string e = MessageOf<ConfigError>([&] { ApplyYamlText("format: kitti\n", "d.yaml", VisitOf(&bad)); });
  EXPECT_TRUE(Contains(e, "d.yaml: format")) << e;
  e = MessageOf<ConfigError>([&] { ApplyYamlText("max_association_diff_s: 0\n", "d.yaml", VisitOf(&bad)); });
  EXPECT_TRUE(Contains(e, "d.yaml: max_association_diff_s")) << e;
  e = MessageOf<ConfigError>([&] { ApplyYamlText("depth_scale: 1000\n", "d.yaml", VisitOf(&bad)); });
  EXPECT_TRUE(Contains(e, "unknown key 'depth_scale'")) << e;

  DatasetOptions same;
  same.indoormcd_depth_dir = "rgb";
  e = MessageOf<ConfigError>([&] { same.Validate(); });
  EXPECT_TRUE(Contains(e, "dataset: indoormcd_depth_dir must differ")) << e;
  DatasetOptions negative;
  negative.indoormcd_gt_header_lines = -1;
  e = MessageOf<ConfigError>([&] { negative.Validate(); });
  EXPECT_TRUE(Contains(e, "indoormcd_gt_header_lines")) << e;
}

TEST(DatasetFormat, DetectsBothLayoutsAndSaysWhatItLookedFor) {
  const std::string tum = test::MakeTempDir("fmt-tum");
  test::WriteTumSequence(tum, test::TumColorStamps(), test::TumDepthStamps());
  EXPECT_EQ(DetectDatasetFormat(tum), "tum");

  const std::string mcd = test::MakeTempDir("fmt-mcd");
  test::WriteImage(mcd + "/front/rgb/1000000000.png", test::TestColor(0));
  test::WriteImage(mcd + "/front/rgb/1066666667.png", test::TestColor(1));
  test::WriteImage(mcd + "/front/depth/1001000000.png", test::TestDepth(1500));
  test::WriteImage(mcd + "/front/depth/1067000000.png", test::TestDepth(1500));
  EXPECT_EQ(DetectDatasetFormat(mcd), "indoormcd");
  DatasetOptions right;
  right.indoormcd_camera = "right";
  std::string e = MessageOf<IoError>([&] { DetectDatasetFormat(mcd, right); });
  EXPECT_EQ(e, mcd + ": unknown dataset layout: found neither " + mcd + "/rgb.txt (TUM RGB-D) nor " + mcd +
                   "/right/rgb (IndoorMCD)");

  e = MessageOf<IoError>([&] { DetectDatasetFormat(mcd + "/nope"); });
  EXPECT_EQ(e, mcd + "/nope: sequence folder not found");

  // OpenSequence dispatches on the detected (or forced) format.
  const auto r_tum = OpenSequence(tum, DatasetOptions{}, 5000.0);
  EXPECT_EQ(r_tum->NumFrames(), 4);
  const auto r_mcd = OpenSequence(mcd, DatasetOptions{}, 1000.0);
  EXPECT_EQ(r_mcd->NumFrames(), 2);
  RgbdFrame f;
  ASSERT_EQ(r_mcd->Next(&f).status, ReadStatus::kOk);
  EXPECT_NEAR(f.DepthAt(0, 0), 1.5, 1e-12);
  DatasetOptions forced;
  forced.format = "tum";
  e = MessageOf<IoError>([&] { OpenSequence(mcd, forced, 1000.0); });
  EXPECT_EQ(e, mcd + "/rgb.txt: TUM image list not found");
}

}  // namespace
}  // namespace mmvo
