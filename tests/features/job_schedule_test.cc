// The model that orders the concurrent extraction jobs (features/job_schedule.h).
#include "features/job_schedule.h"

#include <gtest/gtest.h>

namespace mmvo::internal {
namespace {

// Job 0: the line job (not a point job); 1-3: point detectors; the tail follows the last of them.
const std::vector<char> kIsPoint = {0, 1, 1, 1};

TEST(JobSchedule, OneWorkerRunsEverythingInTurn) {
  const std::vector<double> ms = {3.0, 3.5, 3.5, 1.5};
  for (const std::vector<size_t>& order : {std::vector<size_t>{0, 1, 2, 3}, {3, 2, 1, 0}, {1, 0, 3, 2}}) {
    EXPECT_DOUBLE_EQ(Makespan(order, ms, kIsPoint, 1.5, 1), 13.0);
    EXPECT_DOUBLE_EQ(Makespan(order, ms, kIsPoint, 1.5, 0), 13.0);  // < 1 worker counts as 1
  }
}

TEST(JobSchedule, TheTailWaitsForTheLastPointJobNotTheLastJob) {
  const std::vector<double> ms = {3.0, 3.5, 3.5, 1.5};
  // Two threads: 1 and 2 first (3.5 each); one takes 0 (-> 6.5), the other 3 (-> 5.0), the last
  // point job, so the tail runs there (-> 6.5) beside the line job.
  EXPECT_DOUBLE_EQ(Makespan({1, 2, 0, 3}, ms, kIsPoint, 1.5, 2), 6.5);
  // The line job first: 0 (3.0) and 1 (3.5); 2 after 0 (-> 6.5), 3 after 1 (-> 5.0); the last
  // point job ends at 6.5 and the tail after it.
  EXPECT_DOUBLE_EQ(Makespan({0, 1, 2, 3}, ms, kIsPoint, 1.5, 2), 8.0);
  const std::vector<size_t> best = ShortestOrder(ms, kIsPoint, 1.5, 2);
  EXPECT_DOUBLE_EQ(Makespan(best, ms, kIsPoint, 1.5, 2), 6.5);
  EXPECT_NE(best.front(), 0u);
}

TEST(JobSchedule, ALongLineJobStartsFirst) {
  // The thesis's LSD: the line job outlasts every point job and the tail together.
  const std::vector<double> ms = {24.0, 3.0, 3.0, 1.0};
  const std::vector<size_t> best = ShortestOrder(ms, kIsPoint, 1.5, 2);
  EXPECT_EQ(best.front(), 0u);
  EXPECT_DOUBLE_EQ(Makespan(best, ms, kIsPoint, 1.5, 2), 24.0);
  EXPECT_DOUBLE_EQ(Makespan({1, 2, 3, 0}, ms, kIsPoint, 1.5, 2), 27.0);  // last: 3 + 24
}

TEST(JobSchedule, NothingMeasuredKeepsIndexOrderAndManyJobsGoLongestFirst) {
  EXPECT_EQ(ShortestOrder({0.0, 0.0, 0.0, 0.0}, kIsPoint, 0.0, 2), (std::vector<size_t>{0, 1, 2, 3}));
  const std::vector<double> ms = {1.0, 5.0, 2.0, 5.0, 3.0, 4.0, 0.5};
  const std::vector<char> points(ms.size(), 1);
  EXPECT_EQ(ShortestOrder(ms, points, 1.0, 2), (std::vector<size_t>{1, 3, 5, 4, 2, 0, 6}));
}

TEST(JobSchedule, NoPointJobMeansNoTail) { EXPECT_DOUBLE_EQ(Makespan({0}, {2.0}, {0}, 5.0, 2), 2.0); }

}  // namespace
}  // namespace mmvo::internal
