#include "synthesis/lmi_dsdp.hpp"

#include <dsdp5.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"

namespace sliver {
namespace {

const char* reason_text(DSDPTerminationReason r) {
  switch (r) {
    case DSDP_CONVERGED: return "converged";
    case DSDP_INFEASIBLE_START: return "infeasible start";
    case DSDP_SMALL_STEPS: return "small steps";
    case DSDP_INDEFINITE_SCHUR_MATRIX: return "indefinite Schur matrix";
    case DSDP_MAX_IT: return "iteration limit";
    case DSDP_NUMERICAL_ERROR: return "numerical error";
    case DSDP_UPPERBOUND: return "objective bound reached";
    case DSDP_USER_TERMINATION: return "user termination";
    default: return "not finished";
  }
}
const char* type_text(DSDPSolutionType t) {
  switch (t) {
    case DSDP_PDFEASIBLE: return "primal and dual feasible";
    case DSDP_UNBOUNDED: return "dual unbounded";
    case DSDP_INFEASIBLE: return "dual infeasible";
    default: return "feasibility unknown";
  }
}

}  // namespace

LmiProblem::Solution LmiProblem::solve(const LmiSolverOptions& options) const {
  NearestRounding nearest;  // DSDP and LAPACK assume round-to-nearest
  Solution sol;
  DSDP dsdp = nullptr;
  if (DSDPCreate(m_, &dsdp) != 0) {
    sol.status = "DSDPCreate failed";
    return sol;
  }
  std::unique_ptr<DSDP_C, int (*)(DSDP)> guard(dsdp, DSDPDestroy);
  for (int i = 1; i <= m_; ++i) DSDPSetDualObjective(dsdp, i, b_[i]);
  SDPCone cone = nullptr;
  DSDPCreateSDPCone(dsdp, static_cast<int>(blocks_.size()), &cone);
  // DSDP keeps pointers to the data: it lives in `storage` until DSDPDestroy.
  std::vector<std::pair<std::vector<int>, std::vector<double>>> storage;
  storage.reserve(blocks_.size() * (m_ + 1));
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const int blk = static_cast<int>(k);
    SDPConeSetBlockSize(cone, blk, blocks_[k].size);
    for (int var = 0; var <= m_; ++var) {
      const auto& e = blocks_[k].entries[var];
      if (e.empty()) continue;
      auto& [idx, val] = storage.emplace_back();
      for (const auto& [index, value] : e) {
        idx.push_back(index);
        val.push_back(var == 0 ? value : -value);
      }
      SDPConeSetASparseVecMat(cone, blk, var, blocks_[k].size, 1.0, 0, idx.data(), val.data(),
                              static_cast<int>(idx.size()));
    }
  }
  DSDPSetMaxIts(dsdp, options.max_iterations);
  DSDPSetGapTolerance(dsdp, options.gap_tolerance);
  if (DSDPSetup(dsdp) != 0) {
    sol.status = "DSDPSetup failed";
    return sol;
  }
  const int solve_rc = DSDPSolve(dsdp);
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  DSDPStopReason(dsdp, &reason);
  DSDPGetSolutionType(dsdp, &type);
  DSDPGetIts(dsdp, &sol.iterations);
  sol.status = std::string(reason_text(reason)) + ", " + type_text(type);
  if (solve_rc != 0) sol.status += ", DSDPSolve returned " + std::to_string(solve_rc);
  sol.y.assign(m_ + 1, 0.0);
  DSDPGetY(dsdp, sol.y.data() + 1, m_);
  DSDPGetR(dsdp, &sol.infeasibility);
  if (sol.infeasibility > 0.0) sol.status += ", infeasibility r = " + format_double(sol.infeasibility);
  // Whatever the solver claims, a finite y is worth the interval proof.
  sol.usable = std::all_of(sol.y.begin(), sol.y.end(), [](double v) { return std::isfinite(v); });
  sol.found_none = type == DSDP_INFEASIBLE || sol.infeasibility > 0.0;
  return sol;
}

}  // namespace sliver
