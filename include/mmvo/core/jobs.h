// How a stage hands out independent jobs: a RunJobs runs fn(k) once for every k in [0, n), possibly
// on several threads, and returns when all have returned (rethrowing a job's exception). Stages
// that take one write each job's output to its own place, so their results do not depend on it;
// without one (null) they run the jobs one by one.
#pragma once

#include <cstddef>
#include <functional>

namespace mmvo {

using RunJobs = std::function<void(size_t n, const std::function<void(size_t)>& fn)>;

// Runs the jobs with `run` if given, else in order on the calling thread.
inline void RunAll(const RunJobs* run, size_t n, const std::function<void(size_t)>& fn) {
  if (run != nullptr && *run) {
    (*run)(n, fn);
  } else {
    for (size_t k = 0; k < n; ++k) fn(k);
  }
}

}  // namespace mmvo
