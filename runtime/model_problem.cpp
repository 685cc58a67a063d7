#include "runtime/model_problem.hpp"

#include <stdexcept>

#include "verify/spec_json.hpp"

namespace sliver::runtime {

namespace {

verify::VariableRange exact_range(const std::string& name, double lo, double hi) {
  if (!(lo <= hi)) throw std::invalid_argument("'" + name + "': empty range");
  return {name, Interval(lo, hi, true), Interval(lo, hi, true)};
}

}  // namespace

ModelProblem::ModelProblem() : symbols_(1000) {}

expr::Expr ModelProblem::state(const std::string& name, double lo, double hi) {
  if (!problem_.params.empty()) throw std::logic_error("ModelProblem: states before parameters");
  problem_.states.push_back(exact_range(name, lo, hi));
  return expr::variable(static_cast<int>(problem_.states.size() - 1), name);
}

expr::Expr ModelProblem::param(const std::string& name, double lo, double hi) {
  problem_.params.push_back(exact_range(name, lo, hi));
  return expr::variable(next_param_++, name);
}

expr::Expr ModelProblem::state(const std::string& name, const std::string& lo, const std::string& hi) {
  if (!problem_.params.empty()) throw std::logic_error("ModelProblem: states before parameters");
  problem_.states.push_back(verify::read_range(name, Json::array({lo, hi})));
  return expr::variable(static_cast<int>(problem_.states.size() - 1), name);
}

expr::Expr ModelProblem::param(const std::string& name, const std::string& lo, const std::string& hi) {
  problem_.params.push_back(verify::read_range(name, Json::array({lo, hi})));
  return expr::variable(next_param_++, name);
}

void ModelProblem::exclude(const std::vector<std::pair<double, double>>& box) {
  if (box.size() != problem_.states.size()) throw std::logic_error("ModelProblem: one exclude range per state");
  problem_.exclude.clear();
  for (const auto& [lo, hi] : box) problem_.exclude.push_back({Interval(lo, hi, true), Interval(lo, hi, true)});
}

void ModelProblem::constrain(const expr::Expr& h) { problem_.constraints.push_back(expr::to_string(h)); }

verify::ItoProblem ModelProblem::finish(const std::vector<expr::Expr>& drift,
                                        const std::vector<std::vector<expr::Expr>>& diffusion,
                                        const Eigen::MatrixXd& P, const Eigen::VectorXd& q, double min_width) {
  const std::size_t n = problem_.states.size();
  if (drift.size() != n || (!diffusion.empty() && diffusion.size() != n) || static_cast<std::size_t>(P.rows()) != n ||
      static_cast<std::size_t>(P.cols()) != n || static_cast<std::size_t>(q.size()) != n)
    throw std::logic_error("ModelProblem: sizes do not match the states");
  verify::ItoProblem p = problem_;
  for (const auto& f : drift) p.drift.push_back(expr::to_string(f));
  for (const auto& row : diffusion) {
    std::vector<std::string> r;
    for (const auto& g : row) r.push_back(expr::to_string(g));
    p.diffusion.push_back(std::move(r));
  }
  // P exactly symmetric: the verifier refuses anything else.
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> row;
    for (std::size_t j = 0; j < n; ++j) {
      const auto a = static_cast<Eigen::Index>(std::min(i, j)), b = static_cast<Eigen::Index>(std::max(i, j));
      row.push_back(plants::exact_text(P(a, b)));
    }
    p.lyapunov_matrix.push_back(std::move(row));
  }
  for (std::size_t i = 0; i < n; ++i) p.rates.push_back(plants::exact_text(q(static_cast<Eigen::Index>(i))));
  p.constants = symbols_.constants();
  p.min_width = min_width;
  return p;
}

}  // namespace sliver::runtime
