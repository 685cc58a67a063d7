// Block linear matrix inequalities  F_0 + sum_i y_i F_i >= 0  (each F symmetric, one per block and
// variable) with a linear objective  max b^T y, solved by DSDP 5.8 (dual-scaling interior point,
// Debian libdsdp-dev). DSDP's own form is  max b^T y  s.t.  C - sum_i y_i A_i >= 0, so C = F_0 and
// A_i = -F_i. Variables are numbered 1..m as in DSDP; variable 0 names the constant term F_0.
// The result is a floating-point candidate only: nothing here is proved.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sliver {

struct LmiSolverOptions {
  int max_iterations = 300;     // DSDP iteration limit
  double gap_tolerance = 1e-7;  // relative duality gap at which DSDP stops
};

class LmiProblem {
 public:
  explicit LmiProblem(int num_variables) : m_(num_variables), b_(num_variables + 1, 0.0) {}

  int add_block(int size) {
    blocks_.push_back(Block{size, std::vector<std::map<int, double>>(m_ + 1)});
    return static_cast<int>(blocks_.size()) - 1;
  }
  // Adds `value` to entries (i, j) and (j, i) of F_var in `block`.
  void add(int block, int var, int i, int j, double value) {
    if (value == 0.0) return;
    if (i < j) std::swap(i, j);
    blocks_[block].entries[var][i * (i + 1) / 2 + j] += value;
  }
  // Adds the symmetric matrix g (lower triangle read) at rows/cols offset.. of F_var.
  void add_symmetric(int block, int var, int offset, const Eigen::MatrixXd& g) {
    for (Eigen::Index i = 0; i < g.rows(); ++i)
      for (Eigen::Index j = 0; j <= i; ++j) add(block, var, offset + i, offset + j, g(i, j));
  }
  void set_objective(int var, double value) { b_[var] = value; }

  struct Solution {
    std::vector<double> y;  // y[0] unused
    std::string status;
    int iterations = 0;
    double infeasibility = 0.0;  // DSDP's r: C - A^T y + r I >= 0 is what y satisfies
    bool usable = false;
    bool found_none = false;  // DSDP ended without a feasible point (not a proof that none exists)
  };

  // Runs DSDP in a round-to-nearest scope. The solver's verdict is advice: callers prove what they use.
  Solution solve(const LmiSolverOptions& options) const;

 private:
  struct Block {
    int size;
    std::vector<std::map<int, double>> entries;  // per variable: packed lower index -> value
  };
  int m_;
  std::vector<double> b_;
  std::vector<Block> blocks_;
};

}  // namespace sliver
