// CmeOptions (validation, YAML) and CME's input helpers (CmeInput::WithPoints, PointSigmaPx).
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/estimation/cme.h"

namespace mmvo {
namespace {

TEST(Cme, WithPointsKeepsSigmasDepthsLinesAndThePrior) {
  CmeInput in;
  for (int i = 0; i < 4; ++i) {
    in.points_source.push_back(Vec3(i, 0, 1));
    in.pixels_target.push_back(Vec2(i, i));
    in.point_sigma_px.push_back(1.0 + i);
    in.depth_target_m.push_back(2.0 + i);
  }
  in.lines.resize(3);
  in.rotation_prior.enabled = true;
  const CmeInput sub = in.WithPoints({3, 1});
  ASSERT_EQ(sub.points_source.size(), 2u);
  EXPECT_EQ(sub.points_source[0], Vec3(3, 0, 1));
  EXPECT_EQ(sub.pixels_target[1], Vec2(1, 1));
  EXPECT_EQ(sub.point_sigma_px, (std::vector<double>{4.0, 2.0}));
  EXPECT_EQ(sub.depth_target_m, (std::vector<double>{5.0, 3.0}));
  EXPECT_EQ(sub.lines.size(), 3u);
  EXPECT_TRUE(sub.rotation_prior.enabled);
  CmeInput plain = in;
  plain.point_sigma_px.clear();
  plain.depth_target_m.clear();
  EXPECT_TRUE(plain.WithPoints({0}).point_sigma_px.empty());
  EXPECT_TRUE(plain.WithPoints({0}).depth_target_m.empty());
}

TEST(Cme, PointSigmaFollowsTheOctaveWhenAsked) {
  CmeOptions o;
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 0), 1.0);
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 3), 1.2 * 1.2 * 1.2);
  o.octave_sigmas = false;
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 3), 1.0);
}

void ExpectConfigError(const std::function<void(CmeOptions*)>& edit, const std::string& key) {
  CmeOptions o;
  edit(&o);
  try {
    o.Validate();
    FAIL() << "expected ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(CmeOptions, ValidationNamesTheKey) {
  EXPECT_NO_THROW(CmeOptions{}.Validate());
  ExpectConfigError([](CmeOptions* o) { o->loss_scale_px = -1.0; }, "tracker.cme.loss_scale_px");
  ExpectConfigError([](CmeOptions* o) { o->mode = "parallel"; }, "tracker.cme.mode");
  ExpectConfigError([](CmeOptions* o) { o->loss = "tukey"; }, "tracker.cme.loss");
  ExpectConfigError([](CmeOptions* o) { o->max_iterations = 0; }, "tracker.cme.max_iterations");
  ExpectConfigError([](CmeOptions* o) { o->line_weight = -0.5; }, "tracker.cme.line_weight");
  ExpectConfigError([](CmeOptions* o) { o->min_lines = 2; }, "tracker.cme.min_lines");
  ExpectConfigError([](CmeOptions* o) { o->gate_px = 1.0; }, "tracker.cme.gate_px");
}

TEST(CmeOptions, YamlRoundTrip) {
  CmeOptions o;
  ApplyYamlText("mode: joint\nloss: cauchy\nline_weight: 0.5\n", "cme.yaml", VisitOf(&o));
  EXPECT_EQ(o.mode, "joint");
  EXPECT_EQ(o.loss, "cauchy");
  EXPECT_DOUBLE_EQ(o.line_weight, 0.5);
  try {
    ApplyYamlText("line_wieght: 0.5\n", "cme.yaml", VisitOf(&o));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cme.yaml: unknown key 'line_wieght'"), std::string::npos) << e.what();
  }
  EXPECT_NE(DumpYaml(VisitOf(&o)).find("loss_scale_px: 1.5"), std::string::npos);
}

}  // namespace
}  // namespace mmvo
