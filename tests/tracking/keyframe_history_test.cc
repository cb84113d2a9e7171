// The tracker's keyframe history: keyframe changes, the selector's choice among kept candidates,
// and bundle adjustment corrections moving what was tracked against the keyframe.
#include "tracking/keyframe_history.h"

#include <gtest/gtest.h>

namespace mmvo {
namespace {

KeyframeCandidate Candidate(int index, double x) {
  KeyframeCandidate c;
  c.frame_index = index;
  c.timestamp_s = index / 30.0;
  c.T_origin_cam.translation() = Vec3(x, 0, 0);
  c.num_valid_points = 200;
  c.correspondences = 150;
  return c;
}

KeyframeObservation Observation(int index, int inliers) { return {index, 150, inliers, 200, true, true}; }

TEST(KeyframeHistory, SetKeyframeLogsItAndReturnsThePreviousOne) {
  KeyframeHistory h{TrackerOptions{}};
  EXPECT_FALSE(h.keyframe());
  Isometry3 T_output_origin = Isometry3::Identity();
  T_output_origin.translation() = Vec3(0, 0, 1);
  EXPECT_FALSE(h.SetKeyframe(Candidate(0, 0.0), -1, 3, T_output_origin));
  const auto previous = h.SetKeyframe(Candidate(5, 0.1), 150, 3, T_output_origin);
  ASSERT_TRUE(previous);
  EXPECT_EQ(previous->frame_index, 0);
  EXPECT_EQ(h.keyframe()->frame_index, 5);
  ASSERT_EQ(h.log().size(), 2u);
  EXPECT_EQ(h.log()[1].origin_id, 3);
  EXPECT_TRUE(h.log()[1].T_origin_kf.translation().isApprox(Vec3(0.1, 0, 1)));  // in the output frame
  h.Clear();
  EXPECT_FALSE(h.keyframe());
  EXPECT_FALSE(h.last_tracked());
  EXPECT_EQ(h.log().size(), 2u) << "the log outlives an origin";
}

TEST(KeyframeHistory, TheSimpleSelectorChoosesTheCurrentFrame) {
  TrackerOptions o;
  o.keyframe.simple.min_inliers = 100;
  KeyframeHistory h{o};
  h.SetKeyframe(Candidate(0, 0.0), -1, 0, Isometry3::Identity());
  EXPECT_FALSE(h.Select(Observation(1, 180), Candidate(1, 0.01)));
  const auto choice = h.Select(Observation(2, 90), Candidate(2, 0.02));
  ASSERT_TRUE(choice);
  EXPECT_TRUE(choice->is_current);
  EXPECT_EQ(choice->frame_index, 2);
  // Too little depth to anchor: no keyframe change.
  KeyframeObservation shallow = Observation(3, 90);
  shallow.can_anchor = false;
  EXPECT_FALSE(h.Select(shallow, Candidate(3, 0.03)));
}

TEST(KeyframeHistory, TheTwoStageSelectorChoosesAKeptCandidate) {
  TrackerOptions o;
  o.keyframe.selector = "two_stage";
  KeyframeHistory h{o};
  h.SetKeyframe(Candidate(0, 0.0), -1, 0, Isometry3::Identity());
  std::optional<KeyframeHistory::Choice> choice;
  int frame = 1;
  // Inliers fall below half the keyframe's 200 robust features, then below the absolute minimum.
  for (; frame < 40 && !choice; ++frame)
    choice = h.Select(Observation(frame, frame < 20 ? 90 : 50), Candidate(frame, 0.01 * frame));
  ASSERT_TRUE(choice) << "no keyframe chosen";
  if (!choice->is_current) {
    EXPECT_EQ(choice->earlier.frame_index, choice->frame_index);
    EXPECT_LT(choice->frame_index, frame - 1);
  }
}

TEST(KeyframeHistory, CorrectionsMoveTheLogCandidatesAndTheLastTrackedFrame) {
  TrackerOptions o;
  o.keyframe.selector = "two_stage";
  KeyframeHistory h{o};
  h.SetKeyframe(Candidate(0, 0.0), -1, 0, Isometry3::Identity());
  h.SetLastTracked(Candidate(1, 0.05));
  Isometry3 delta = Isometry3::Identity();
  delta.translation() = Vec3(0, 0.2, 0);
  // The map's pose of keyframe 0 after the solve.
  const auto pose_of = [](int id, Isometry3* T) {
    if (id != 0) return false;
    *T = Isometry3::Identity();
    T->translation() = Vec3(0, 0.2, 0);
    return true;
  };
  const auto moved = h.ApplyCorrections({{0, delta}}, pose_of, Isometry3::Identity());
  ASSERT_TRUE(moved);
  EXPECT_TRUE(moved->isApprox(delta));
  EXPECT_TRUE(h.log()[0].T_origin_kf.translation().isApprox(Vec3(0, 0.2, 0)));
  EXPECT_TRUE(h.last_tracked()->T_origin_cam.translation().isApprox(Vec3(0.05, 0.2, 0)));
  // A correction of another keyframe leaves what was tracked against this one.
  EXPECT_FALSE(h.ApplyCorrections({{7, delta}}, pose_of, Isometry3::Identity()));
}

}  // namespace
}  // namespace mmvo
