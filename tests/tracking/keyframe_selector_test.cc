#include "mmvo/tracking/keyframe_selector.h"

#include <gtest/gtest.h>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

KeyframeObservation Obs(int frame, int inliers, bool tracked = true) {
  KeyframeObservation o;
  o.frame_index = frame;
  o.num_inliers = inliers;
  o.num_matches = inliers + 20;
  o.tracked = tracked;
  return o;
}

TEST(SimpleKeyframeSelector, ScriptedInlierSequence) {
  KeyframeOptions options;
  options.simple.min_inliers = 100;
  options.simple.min_inlier_ratio = 0.5;
  auto sel = CreateKeyframeSelector(options);
  sel->OnNewKeyframe(0, -1);
  EXPECT_FALSE(sel->Observe(Obs(1, 400)).new_keyframe);  // reference: 400
  EXPECT_FALSE(sel->Observe(Obs(2, 300)).new_keyframe);
  EXPECT_FALSE(sel->Observe(Obs(3, 0, false)).new_keyframe);  // untracked frames never anchor
  EXPECT_FALSE(sel->Observe(Obs(4, 201)).new_keyframe);
  const KeyframeDecision d = sel->Observe(Obs(5, 199));  // below 50 % of 400
  EXPECT_TRUE(d.new_keyframe);
  EXPECT_EQ(d.keyframe_frame_index, 5);
  sel->OnNewKeyframe(5, 150);
  EXPECT_FALSE(sel->Observe(Obs(6, 150)).new_keyframe);  // new reference: 150
  EXPECT_TRUE(sel->Observe(Obs(7, 99)).new_keyframe);    // below the absolute 100
}

TEST(SimpleKeyframeSelector, MaxFrames) {
  KeyframeOptions options;
  options.simple.max_frames = 3;
  auto sel = CreateKeyframeSelector(options);
  sel->OnNewKeyframe(0, -1);
  EXPECT_FALSE(sel->Observe(Obs(1, 500)).new_keyframe);
  EXPECT_FALSE(sel->Observe(Obs(2, 500)).new_keyframe);
  EXPECT_TRUE(sel->Observe(Obs(3, 500)).new_keyframe);
}

TEST(KeyframeSelectorRegistry, UnknownNameListsRegistered) {
  KeyframeOptions options;
  options.selector = "magic";
  try {
    CreateKeyframeSelector(options);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown selector 'magic'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("simple"), std::string::npos);
  }
  EXPECT_THROW(options.Validate(), ConfigError);
}

}  // namespace
}  // namespace mmvo

namespace mmvo {
namespace {

KeyframeObservation Frame(int index, int inliers, int matches, int keyframe_features = 400, bool can_anchor = true) {
  KeyframeObservation o;
  o.frame_index = index;
  o.num_inliers = inliers;
  o.num_matches = matches;
  o.keyframe_features = keyframe_features;
  o.tracked = true;
  o.can_anchor = can_anchor;
  return o;
}

std::unique_ptr<KeyframeSelector> TwoStage() {
  KeyframeOptions options;
  options.selector = "two_stage";
  return CreateKeyframeSelector(options);
}

TEST(TwoStageKeyframeSelector, CollectsAfterFiveWeakFramesAndPicksTheBestOfTheWindow) {
  auto sel = TwoStage();
  sel->OnNewKeyframe(0, -1);
  for (int i = 1; i <= 10; ++i) {  // strong frames: >= 50 % of the keyframe's 400 robust features
    const KeyframeDecision d = sel->Observe(Frame(i, 300, 320));
    EXPECT_FALSE(d.keep_candidate);
    EXPECT_FALSE(d.new_keyframe);
  }
  for (int i = 11; i <= 14; ++i) EXPECT_FALSE(sel->Observe(Frame(i, 190, 250)).keep_candidate);  // 4 weak
  EXPECT_TRUE(sel->Observe(Frame(15, 190, 250)).keep_candidate);  // the 5th weak frame starts the collection
  // Ratings (inliers / matches): 16: 0.72, 17: 0.90 (best), 18: 0.60, 19: no depth, 20 triggers.
  EXPECT_TRUE(sel->Observe(Frame(16, 180, 250)).keep_candidate);
  EXPECT_TRUE(sel->Observe(Frame(17, 171, 190)).keep_candidate);
  EXPECT_TRUE(sel->Observe(Frame(18, 150, 250)).keep_candidate);
  EXPECT_FALSE(sel->Observe(Frame(19, 140, 150, 400, false)).keep_candidate);  // cannot anchor: not kept
  // No keyframe history in this origin yet: only the absolute 100 triggers stage 2.
  const KeyframeDecision d = sel->Observe(Frame(20, 90, 200));
  EXPECT_TRUE(d.new_keyframe);
  // 20 frames since the keyframe -> the last 25 % = 5 frames (16..20); the best rated is 17.
  EXPECT_EQ(d.keyframe_frame_index, 17) << d.reason;
}

// The thesis's own example (§4.6): the keyframe was inserted 21 frames before the decision point,
// so only the last five frames (17..21) are eligible; frame 16, rated best, is one too early.
TEST(TwoStageKeyframeSelector, KeyframeTwentyOneFramesAgoLeavesTheLastFiveFrames) {
  auto sel = TwoStage();
  sel->OnNewKeyframe(0, -1);
  for (int i = 1; i <= 10; ++i) EXPECT_FALSE(sel->Observe(Frame(i, 300, 320)).keep_candidate);
  for (int i = 11; i <= 15; ++i) sel->Observe(Frame(i, 190, 250));  // the 5th weak frame (15) starts collecting
  EXPECT_TRUE(sel->Observe(Frame(16, 199, 200)).keep_candidate);    // rating 0.995: the best, outside the window
  EXPECT_TRUE(sel->Observe(Frame(17, 150, 250)).keep_candidate);    // 0.60
  EXPECT_TRUE(sel->Observe(Frame(18, 160, 200)).keep_candidate);    // 0.80: the best inside
  EXPECT_TRUE(sel->Observe(Frame(19, 150, 220)).keep_candidate);    // 0.68
  EXPECT_TRUE(sel->Observe(Frame(20, 140, 200)).keep_candidate);    // 0.70
  const KeyframeDecision d = sel->Observe(Frame(21, 90, 200));      // below 100: stage 2 fires
  ASSERT_TRUE(d.new_keyframe);
  EXPECT_EQ(d.keyframe_frame_index, 18) << d.reason;
  EXPECT_NE(d.reason.find("last 5 frames"), std::string::npos) << d.reason;
}

TEST(TwoStageKeyframeSelector, MedianOfKeyframeCorrespondencesTriggersStageTwo) {
  auto sel = TwoStage();
  sel->OnNewKeyframe(0, -1);
  sel->OnNewKeyframe(10, 260);
  sel->OnNewKeyframe(20, 240);
  sel->OnNewKeyframe(30, 250);  // median 250
  for (int i = 31; i <= 34; ++i) EXPECT_FALSE(sel->Observe(Frame(i, 195, 220)).new_keyframe);
  // 5th weak frame: collection starts, and 195 < median 250 fires stage 2 at once; window = 3 frames
  // (32..35), of which only 35 was collected.
  const KeyframeDecision d = sel->Observe(Frame(35, 195, 220));
  EXPECT_TRUE(d.keep_candidate);
  EXPECT_TRUE(d.new_keyframe);
  EXPECT_EQ(d.keyframe_frame_index, 35);
}

TEST(TwoStageKeyframeSelector, UntrackedFrameBreaksTheStreakAndNewOriginForgetsHistory) {
  auto sel = TwoStage();
  sel->OnNewKeyframe(0, -1);
  for (int i = 1; i <= 4; ++i) sel->Observe(Frame(i, 150, 200));
  KeyframeObservation lost = Frame(5, 0, 0);
  lost.tracked = false;
  sel->Observe(lost);
  for (int i = 6; i <= 9; ++i) EXPECT_FALSE(sel->Observe(Frame(i, 150, 200)).keep_candidate);
  EXPECT_TRUE(sel->Observe(Frame(10, 150, 200)).keep_candidate);

  sel->OnNewKeyframe(20, 500);  // history: 500
  sel->OnNewKeyframe(40, -1);   // new origin: history forgotten, so 150 inliers (>= 100) never trigger
  for (int i = 41; i <= 60; ++i) EXPECT_FALSE(sel->Observe(Frame(i, 150, 200)).new_keyframe);
}

TEST(TwoStageKeyframeSelector, CandidatesAreBounded) {
  KeyframeOptions options;
  options.selector = "two_stage";
  options.two_stage.max_candidates = 4;
  options.two_stage.window_share = 1.0;  // the whole span since the keyframe is eligible
  auto sel = CreateKeyframeSelector(options);
  sel->OnNewKeyframe(0, -1);
  sel->Observe(Frame(1, 150, 151));  // best rating, but it falls out of the bounded collection
  for (int i = 2; i <= 5; ++i) sel->Observe(Frame(i, 150, 151));
  for (int i = 6; i <= 9; ++i) sel->Observe(Frame(i, 150, 300));
  const KeyframeDecision d = sel->Observe(Frame(10, 50, 300));
  EXPECT_TRUE(d.new_keyframe);
  EXPECT_GE(d.keyframe_frame_index, 7);  // only the last 4 candidates are kept
}

}  // namespace
}  // namespace mmvo
