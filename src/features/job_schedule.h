// Which concurrent extraction job starts first (FeatureExtractor, parallel mode): a model of
// the extractor's threads taking jobs from a shared queue (job_pool.h), and the order it finds
// quickest. Only the
// scheduling depends on it, never a result. Internal to libmmvo.
#pragma once

#include <cstddef>
#include <vector>

namespace mmvo::internal {

// The time list scheduling on `workers` threads takes for the jobs in `order` (each thread that
// becomes free takes the next job; expected times `ms`, indexed by job), where the thread that
// finishes the last job with `is_point` set runs `tail_ms` (the description, which needs every
// point set) before it takes another. workers < 1 counts as 1.
double Makespan(const std::vector<size_t>& order, const std::vector<double>& ms, const std::vector<char>& is_point,
                double tail_ms, int workers);

// The order of the jobs that Makespan() finds shortest for the expected times: every order for up
// to 6 jobs (720 simulations of a few steps), else longest first. Ties keep the earlier order (the
// index order first), so with nothing measured yet the jobs start in index order.
std::vector<size_t> ShortestOrder(const std::vector<double>& ms, const std::vector<char>& is_point, double tail_ms,
                                  int workers);

}  // namespace mmvo::internal
