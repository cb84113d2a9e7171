// Internal to the window bundle adjustment: the Levenberg–Marquardt passes over a problem of
// keyframe poses (6 parameters) and landmarks (3), behind one interface with two solvers:
//
//  - schur_lm (default): MMVO's own. Fixed-size blocks throughout — per observation a 2x6 / 3x6
//    pose and a 2x3 / 3x3 landmark Jacobian, per landmark a 3x3 block it eliminates — and the
//    reduced camera system (6 x free keyframes) dense. Nothing is built per pass but the arrays
//    of the normal equations; constant keyframes get no Jacobian.
//  - ceres: the same residuals and loss through ceres::Problem with DENSE_SCHUR (the reference:
//    its per-block bookkeeping and the dynamic Schur eliminator that the mixed 2- and 3-row blocks
//    select cost about three times as much).
//
// Both follow Ceres' trust-region rules (the damping diag(JᵀJ) / radius, radius updates, the
// function / gradient / parameter tolerances), so their passes end alike; results agree to the
// solvers' tolerances, not to the bit.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "map/ba_residuals.h"
#include "mmvo/map/map_options.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {
namespace ba_internal {

// The solve's variables, keyed by keyframe / landmark id (addresses stay put).
struct BaParameters {
  std::map<int, std::array<double, 6>> poses;   // T_kf_origin
  std::map<int, std::array<double, 3>> points;  // p_origin
};

struct PassSummary {
  bool ok = false;          // false: cancelled or a numerical failure (message)
  bool converged = false;   // a tolerance was met (else the iterations ran out)
  int iterations = 0;       // steps tried, accepted or not
  double initial_cost = 0;  // 1/2 sum of rho(|r|²) at the start of the pass
  double final_cost = 0;
  std::string message;
};

// One solver over the observations of `problem` with active[i] set; parameters are read from and
// written to `x`. Deactivate(i) removes observation i from later passes.
class BaSolver {
 public:
  virtual ~BaSolver() = default;
  virtual PassSummary RunPass(int max_iterations) = 0;
  virtual void Deactivate(size_t observation) = 0;
};

// The solvers by name (MapBaOptions::solver): `cancel` (may be null) ends a pass when set;
// `yield` (not null) is waited on at iteration boundaries and before each observation's
// evaluation. Throws ConfigError for an unknown name.
std::unique_ptr<BaSolver> MakeBaSolver(const std::string& name, const BaProblem& problem, const MapBaOptions& options,
                                       const std::vector<char>& active, BaParameters* x,
                                       const std::atomic<bool>* cancel, ExtractionYield* yield);
std::unique_ptr<BaSolver> MakeSchurLmSolver(const BaProblem& problem, const MapBaOptions& options,
                                            const std::vector<char>& active, BaParameters* x,
                                            const std::atomic<bool>* cancel, ExtractionYield* yield);
std::unique_ptr<BaSolver> MakeCeresSolver(const BaProblem& problem, const MapBaOptions& options,
                                          const std::vector<char>& active, BaParameters* x,
                                          const std::atomic<bool>* cancel, ExtractionYield* yield);

// The gyro's relative rotation between two keyframes (BaRotationTerm), automatic derivatives:
// residual L Log(R_from_to^T R_from R_to^T), poses as 6 parameters each.
ceres::CostFunction* MakeRelativeRotationCost(const RotationPrior& prior);

}  // namespace ba_internal
}  // namespace mmvo
