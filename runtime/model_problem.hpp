// An Itô/Lyapunov problem (verify::ItoProblem) built from a model written once (plants/model_scalar.hpp)
// and instantiated with expr::Expr: the states and parameters are declared here, in order (the vectors
// of ItoProblem keep it: the state order is the declaration order), the model's numbers become named
// constants with their exact double text, and each drift / diffusion / constraint entry is the model's
// expression printed by expr::to_string (which parses back to the same expression).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "numerics/expression.hpp"
#include "plants/model_scalar.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::runtime {

class ModelProblem {
 public:
  ModelProblem();
  // Declare all states before the parameters. Bounds are doubles (exact ranges).
  expr::Expr state(const std::string& name, double lo, double hi);
  expr::Expr param(const std::string& name, double lo, double hi);
  // Ranges written as decimal text ("-1.41"): enclosed outward, as a spec file's bounds are.
  expr::Expr state(const std::string& name, const std::string& lo, const std::string& hi);
  expr::Expr param(const std::string& name, const std::string& lo, const std::string& hi);
  // The open box (lo_i, hi_i) removed around each state, one entry per state (in state order).
  void exclude(const std::vector<std::pair<double, double>>& box);
  // h <= 0 restricts the region.
  void constrain(const expr::Expr& h);
  plants::SymbolTable<expr::Expr>& symbols() { return symbols_; }

  // V = ½ xᵀ P x, rates q, drift f, diffusion g (n rows, or empty).
  verify::ItoProblem finish(const std::vector<expr::Expr>& drift, const std::vector<std::vector<expr::Expr>>& diffusion,
                            const Eigen::MatrixXd& P, const Eigen::VectorXd& q, double min_width);

 private:
  verify::ItoProblem problem_;
  plants::SymbolTable<expr::Expr> symbols_;
  int next_param_ = 100;
};

}  // namespace sliver::runtime
