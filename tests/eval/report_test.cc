#include "mmvo/eval/report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval/eval_test_util.h"

namespace mmvo {
namespace {

using test::Trans;

// Ground truth steps 0.1 m along x at 30 Hz; the estimate steps 0.11 m: RPE 0.01 m per frame.
EvaluationResult Straight(bool with_frames, bool two_origins) {
  Trajectory gt, est;
  for (int k = 0; k < 12; ++k) {
    gt.push_back({k / 30.0, Trans(0.1 * k, 0, 0)});
    est.push_back({k / 30.0 + 0.001, Trans(0.11 * k, 0, 0)});
  }
  EstimateTrajectory e = SingleOrigin(est);
  if (two_origins) e.origins = {{0, 0, 6}, {3, 6, 12}};
  EvalOptions o;
  o.rpe_delta = "1f";
  std::vector<double> frames;
  for (int k = 0; k < 16; ++k) frames.push_back(k / 30.0);  // 4 frames after the ground truth ends
  return EvaluateTrajectory(gt, e, o, with_frames ? &frames : nullptr);
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Report, JsonHasTheDocumentedKeys) {
  const std::string json = EvaluationJson(Straight(true, false));
  for (const char* key :
       {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rpe_trans_rmse_m", "rpe_trans_mean_m",
        "rpe_trans_median_m", "rpe_trans_max_m", "rpe_rot_rmse_deg", "rpe_rot_mean_deg", "rpe_pairs", "rpe_delta",
        "rpe_convention", "alignment", "associated_poses", "estimated_poses", "completeness", "origins"}) {
    EXPECT_TRUE(Has(json, std::string("\"") + key + "\":")) << key << " missing in " << json;
  }
  // Numbers are written to full double precision (they read back to the same value).
  const nlohmann::json parsed = nlohmann::json::parse(json);
  EXPECT_NEAR(parsed["rpe_trans_rmse_m"].get<double>(), 0.01, 1e-12) << json;
  EXPECT_EQ(parsed["completeness"].get<double>(), 1.0) << json;  // 12 of 12 frames with ground truth
  EXPECT_TRUE(Has(json, "\"rpe_pairs\":11,")) << json;
  EXPECT_TRUE(Has(json, "\"rpe_delta\":\"1f\"")) << json;
  EXPECT_TRUE(Has(json, "\"rpe_convention\":\"evo\"")) << json;
  EXPECT_TRUE(Has(json, "\"alignment\":\"se3\"")) << json;
  EXPECT_TRUE(Has(json, "\"estimated_poses\":12,")) << json;
  EXPECT_TRUE(Has(json, "\"sequence_frames\":16,")) << json;
  EXPECT_TRUE(Has(json, "\"origins\":[{\"origin_id\":0,\"poses\":12,")) << json;
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
}

TEST(Report, CompletenessIsNullWithoutASequence) {
  const std::string json = EvaluationJson(Straight(false, true));
  EXPECT_TRUE(Has(json, "\"completeness\":null")) << json;
  EXPECT_TRUE(Has(json, "\"completeness_share\":null")) << json;
  EXPECT_TRUE(Has(json, "\"scale\":null")) << json;  // two origins: a scale each
  EXPECT_TRUE(Has(json, "{\"origin_id\":3,\"poses\":6,\"associated_poses\":6,")) << json;
}

TEST(Report, SummaryListsTheNumbers) {
  const std::string s = FormatEvaluationSummary(Straight(true, true));
  EXPECT_TRUE(Has(s, "12 estimated, 12 with ground truth within 0.020 s, 2 origins")) << s;
  EXPECT_TRUE(Has(s, "RPE 1f")) << s;
  EXPECT_TRUE(Has(s, "10 pairs (evo convention)")) << s;  // 5 + 5, none across the origins
  EXPECT_TRUE(Has(s, "rmse 0.0100")) << s;
  EXPECT_TRUE(Has(s, "completeness   1.0000  (12 poses of 12 frames with ground truth; 16 frames listed)")) << s;
  EXPECT_TRUE(Has(s, "origin 3")) << s;
  EXPECT_TRUE(Has(s, "share 0.5000")) << s;
  EXPECT_TRUE(Has(FormatEvaluationSummary(Straight(false, false)), "completeness   n/a")) << s;
}

}  // namespace
}  // namespace mmvo
