#include "synthesis/robust_lyapunov.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"
#include "synthesis/lmi_dsdp.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver {
namespace {

using Eigen::MatrixXd;

// Numbering of a symmetric n x n matrix variable (entries i >= j) and of a dense r x c one.
struct SymmetricVariable {
  int first = 1;
  int n = 0;
  int count() const { return n * (n + 1) / 2; }
  int index(int i, int j) const {
    if (i < j) std::swap(i, j);
    return first + i * (i + 1) / 2 + j;
  }
  // The basis matrix E of the entry: e_i e_j^T + e_j e_i^T (i != j) or e_i e_i^T.
  MatrixXd basis(int i, int j) const {
    MatrixXd e = MatrixXd::Zero(n, n);
    e(i, j) = 1.0;
    e(j, i) = 1.0;
    return e;
  }
  MatrixXd value(const std::vector<double>& y) const {
    MatrixXd v(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) v(i, j) = v(j, i) = y[index(i, j)];
    return v;
  }
};

struct DenseVariable {
  int first = 1;
  int rows = 0, cols = 0;
  int count() const { return rows * cols; }
  int index(int i, int j) const { return first + i * cols + j; }
  MatrixXd basis(int i, int j) const {
    MatrixXd e = MatrixXd::Zero(rows, cols);
    e(i, j) = 1.0;
    return e;
  }
  MatrixXd value(const std::vector<double>& y) const {
    MatrixXd v(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) v(i, j) = y[index(i, j)];
    return v;
  }
};

// The Q the SDP is asked to dominate: strictly larger than Q so the rounded P keeps a margin.
MatrixXd design_q(const MatrixXd& q, double inflation) {
  const double rho = q.size() == 0 || q.cwiseAbs().maxCoeff() == 0.0 ? 1.0 : q.cwiseAbs().maxCoeff();
  return (1.0 + inflation) * q + inflation * rho * MatrixXd::Identity(q.rows(), q.cols());
}

struct Candidate {
  MatrixXd p, gain;
  LmiProblem::Solution solution;
  std::string failure;  // set when no candidate could be formed
};

// What the plain and observer SDPs share: P enters `bound` as -P and the top-left n x n corner of
// `upper_left` as +P, and one new block per vertex holds -(A_v^T P + P A_v + Qd). Returns those blocks.
std::vector<int> add_vertex_lyapunov_blocks(LmiProblem& lmi, const SymmetricVariable& P, int bound, int upper_left,
                                            const std::vector<MatrixXd>& a, const MatrixXd& qd) {
  const int n = static_cast<int>(qd.rows());
  std::vector<int> vblocks;
  for (std::size_t v = 0; v < a.size(); ++v) {
    vblocks.push_back(lmi.add_block(n));
    lmi.add_symmetric(vblocks.back(), 0, 0, -qd);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      const MatrixXd e = P.basis(i, j);
      const int var = P.index(i, j);
      lmi.add_symmetric(bound, var, 0, -e);
      lmi.add_symmetric(upper_left, var, 0, e);
      for (std::size_t v = 0; v < a.size(); ++v)
        lmi.add_symmetric(vblocks[v], var, 0, -(a[v].transpose() * e + e * a[v]));
    }
  return vblocks;
}

// min s:  s I - P >= 0,  P >= 0,  -(A_v^T P + P A_v + Qd) >= 0.
Candidate solve_plain(const std::vector<MatrixXd>& a, const MatrixXd& qd, const RobustLyapunovOptions& o) {
  const int n = static_cast<int>(qd.rows());
  SymmetricVariable P{1, n};
  const int s = P.first + P.count();
  LmiProblem lmi(s);
  lmi.set_objective(s, -1.0);
  const int bound = lmi.add_block(n), pos = lmi.add_block(n);
  for (int i = 0; i < n; ++i) lmi.add(bound, s, i, i, 1.0);
  add_vertex_lyapunov_blocks(lmi, P, bound, pos, a, qd);
  Candidate c;
  c.solution = lmi.solve(LmiSolverOptions{o.max_iterations, o.gap_tolerance});
  if (c.solution.usable) c.p = P.value(c.solution.y);
  return c;
}

// Observer, Y = P H_p:  min s + w mu:  s I - P >= 0,  [[P, Y], [Y^T, mu I]] >= 0,
// -(A_v^T P + P A_v - C_v^T Y^T - Y C_v + Qd) >= 0.
Candidate solve_observer(const std::vector<MatrixXd>& a, const std::vector<MatrixXd>& cm, const MatrixXd& qd,
                         const RobustLyapunovOptions& o) {
  const int n = static_cast<int>(qd.rows());
  const int p = static_cast<int>(cm.front().rows());
  SymmetricVariable P{1, n};
  DenseVariable Y{P.first + P.count(), n, p};
  const int s = Y.first + Y.count(), mu = s + 1;
  LmiProblem lmi(mu);
  lmi.set_objective(s, -1.0);
  lmi.set_objective(mu, -o.gain_weight);
  const int bound = lmi.add_block(n), gain = lmi.add_block(n + p);
  for (int i = 0; i < n; ++i) lmi.add(bound, s, i, i, 1.0);
  for (int i = 0; i < p; ++i) lmi.add(gain, mu, n + i, n + i, 1.0);
  const std::vector<int> vblocks = add_vertex_lyapunov_blocks(lmi, P, bound, gain, a, qd);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) {
      const MatrixXd e = Y.basis(i, j);
      const int var = Y.index(i, j);
      lmi.add(gain, var, i, n + j, 1.0);
      for (std::size_t v = 0; v < a.size(); ++v) {
        const MatrixXd yc = e * cm[v];
        lmi.add_symmetric(vblocks[v], var, 0, yc + yc.transpose());
      }
    }
  Candidate c;
  c.solution = lmi.solve(LmiSolverOptions{o.max_iterations, o.gap_tolerance});
  if (!c.solution.usable) return c;
  c.p = P.value(c.solution.y);
  const Eigen::LDLT<MatrixXd> f(c.p);
  if (f.info() != Eigen::Success || !f.isPositive()) {
    c.failure = "the solver's P is not positive definite";
    return c;
  }
  c.gain = f.solve(Y.value(c.solution.y));
  return c;
}

// State feedback, X = P^-1, W = k X, Qd = L L^T:  max t - w mu:  X - t I >= 0,
// [[X, W^T], [W, mu I]] >= 0,  [[-(A_v X + X A_v^T - B_v W - W^T B_v^T), X L], [L^T X, I]] >= 0
// (the Schur complement of A_cl X + X A_cl^T + X Qd X <= 0, i.e. A_cl^T P + P A_cl + Qd <= 0).
Candidate solve_feedback(const std::vector<MatrixXd>& a, const std::vector<MatrixXd>& bm, const MatrixXd& qd,
                         const RobustLyapunovOptions& o) {
  const int n = static_cast<int>(qd.rows());
  const int m = static_cast<int>(bm.front().cols());
  Candidate c;
  const Eigen::LLT<MatrixXd> qf(qd);
  if (qf.info() != Eigen::Success) {
    c.failure = "Q + margin is not positive definite (state feedback needs Q >= 0)";
    return c;
  }
  const MatrixXd l = qf.matrixL();
  SymmetricVariable X{1, n};
  DenseVariable W{X.first + X.count(), m, n};
  const int t = W.first + W.count(), mu = t + 1;
  LmiProblem lmi(mu);
  lmi.set_objective(t, 1.0);
  lmi.set_objective(mu, -o.gain_weight);
  const int bound = lmi.add_block(n), gain = lmi.add_block(n + m);
  for (int i = 0; i < n; ++i) lmi.add(bound, t, i, i, -1.0);
  for (int i = 0; i < m; ++i) lmi.add(gain, mu, n + i, n + i, 1.0);
  std::vector<int> vblocks;
  for (std::size_t v = 0; v < a.size(); ++v) {
    vblocks.push_back(lmi.add_block(2 * n));
    for (int i = 0; i < n; ++i) lmi.add(vblocks.back(), 0, n + i, n + i, 1.0);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      const MatrixXd e = X.basis(i, j);
      const int var = X.index(i, j);
      lmi.add_symmetric(bound, var, 0, e);
      lmi.add_symmetric(gain, var, 0, e);
      MatrixXd g = MatrixXd::Zero(2 * n, 2 * n);
      g.bottomLeftCorner(n, n) = l.transpose() * e;
      g.topRightCorner(n, n) = e * l;
      for (std::size_t v = 0; v < a.size(); ++v) {
        g.topLeftCorner(n, n) = -(a[v] * e + e * a[v].transpose());
        lmi.add_symmetric(vblocks[v], var, 0, g);
      }
    }
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      const MatrixXd e = W.basis(i, j);
      const int var = W.index(i, j);
      lmi.add(gain, var, n + i, j, 1.0);
      for (std::size_t v = 0; v < a.size(); ++v) {
        const MatrixXd bw = bm[v] * e;
        MatrixXd g = MatrixXd::Zero(2 * n, 2 * n);
        g.topLeftCorner(n, n) = bw + bw.transpose();
        lmi.add_symmetric(vblocks[v], var, 0, g);
      }
    }
  c.solution = lmi.solve(LmiSolverOptions{o.max_iterations, o.gap_tolerance});
  if (!c.solution.usable) return c;
  const MatrixXd x = X.value(c.solution.y);
  const Eigen::LDLT<MatrixXd> f(x);
  if (f.info() != Eigen::Success || !f.isPositive()) {
    c.failure = "the solver's X = P^-1 is not positive definite";
    return c;
  }
  c.p = symmetrized(f.solve(MatrixXd::Identity(n, n)));
  c.gain = W.value(c.solution.y) * c.p;
  return c;
}

std::vector<MatrixXd> midpoints(const std::vector<IntervalMatrix>& m) {
  std::vector<MatrixXd> out;
  for (const auto& x : m) out.push_back(midpoint(x));
  return out;
}

// Upper triangle computed, lower mirrored: every symmetric matrix of the family is enclosed.
IntervalMatrix mirrored_upper(const IntervalMatrix& m) {
  IntervalMatrix s = m;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < i; ++j) s(i, j) = m(j, i);
  return s;
}

void check_shapes(const RobustLyapunovProblem& pr) {
  if (pr.a.empty()) throw std::invalid_argument("A: no vertex matrices");
  if (!pr.b.empty() && !pr.c.empty()) throw std::invalid_argument("B and C: give one of them, not both");
  const Eigen::Index n = pr.a.front().rows();
  if (n == 0) throw std::invalid_argument("A must not be empty");
  for (const auto& a : pr.a) {
    require_square(a, "A");
    if (a.rows() != n) throw std::invalid_argument("A: vertex matrices of different sizes");
    require_finite(a, "A");
  }
  auto check_family = [&](const std::vector<IntervalMatrix>& f, const char* name, bool rows_n) {
    if (f.empty()) return;
    if (f.size() != pr.a.size()) throw std::invalid_argument(std::string(name) + ": one matrix per vertex of A");
    for (const auto& x : f) {
      if ((rows_n ? x.rows() : x.cols()) != n || (rows_n ? x.cols() : x.rows()) == 0)
        throw std::invalid_argument(std::string(name) + (rows_n ? ": must have n rows" : ": must have n columns") +
                                    " (n = " + std::to_string(n) + ")");
      if ((rows_n ? x.cols() : x.rows()) != (rows_n ? f.front().cols() : f.front().rows()))
        throw std::invalid_argument(std::string(name) + ": vertex matrices of different sizes");
      require_finite(x, name);
    }
  };
  check_family(pr.b, "B", true);
  check_family(pr.c, "C", false);
  if (pr.q.size() != 0) {
    require_square(pr.q, "Q");
    if (pr.q.rows() != n) throw std::invalid_argument("Q must be n x n (n = " + std::to_string(n) + ")");
    require_finite(pr.q, "Q");
    require_symmetric(pr.q, "Q");
  }
}

}  // namespace

std::vector<IntervalMatrix> point_vertices(const std::vector<Eigen::MatrixXd>& matrices) {
  std::vector<IntervalMatrix> out;
  for (const auto& m : matrices) out.push_back(to_interval(m));
  return out;
}

RobustLyapunovResult robust_lyapunov(const RobustLyapunovProblem& problem, const RobustLyapunovOptions& options) {
  check_shapes(problem);
  const Eigen::Index n = problem.a.front().rows();
  const IntervalMatrix q = problem.q.size() == 0 ? to_interval(MatrixXd::Identity(n, n)) : problem.q;
  RobustLyapunovResult r;
  r.variant = !problem.b.empty()   ? RobustLyapunovVariant::state_feedback
              : !problem.c.empty() ? RobustLyapunovVariant::observer
                                   : RobustLyapunovVariant::lyapunov;
  Candidate cand;
  {
    NearestRounding nearest;
    const MatrixXd qd = design_q(symmetric_midpoint(q), options.q_inflation);
    const std::vector<MatrixXd> a = midpoints(problem.a);
    switch (r.variant) {
      case RobustLyapunovVariant::lyapunov: cand = solve_plain(a, qd, options); break;
      case RobustLyapunovVariant::observer: cand = solve_observer(a, midpoints(problem.c), qd, options); break;
      case RobustLyapunovVariant::state_feedback: cand = solve_feedback(a, midpoints(problem.b), qd, options); break;
    }
  }
  r.solver_status = cand.solution.status;
  r.solver_iterations = cand.solution.iterations;
  r.margin = -std::numeric_limits<double>::infinity();
  r.p_min_eigenvalue = -std::numeric_limits<double>::infinity();
  if (!cand.failure.empty() || cand.p.size() == 0 || !cand.p.allFinite() || !cand.gain.allFinite()) {
    r.status = "no_common_p";
    r.reason = cand.solution.found_none || cand.failure.empty()
                   ? "the SDP solver found no common P (" + cand.solution.status + ")"
                   : cand.failure;
    return r;
  }
  r.p = symmetrized(cand.p);
  r.gain = cand.gain;

  // The proof: P and the gain are fixed doubles; everything else is enclosed.
  const IntervalMatrix pi = to_interval(r.p);
  const IntervalMatrix gi = to_interval(r.gain);
  r.p_min_eigenvalue = symmetric_spectrum_bounds(pi).lambda_min.lower();
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < problem.a.size(); ++v) {
    IntervalMatrix minus_m;
    {
      UpwardRounding up;
      IntervalMatrix f = problem.a[v];
      if (r.variant == RobustLyapunovVariant::state_feedback) f -= problem.b[v] * gi;
      if (r.variant == RobustLyapunovVariant::observer) f -= gi * problem.c[v];
      const IntervalMatrix fp = f.transpose() * pi;
      minus_m = mirrored_upper(-(fp + fp.transpose() + q));
    }
    const double lower = symmetric_spectrum_bounds(minus_m).lambda_min.lower();
    if (!(lower >= margin)) {
      margin = std::isnan(lower) ? -std::numeric_limits<double>::infinity() : lower;
      r.worst_vertex = static_cast<int>(v);
    }
  }
  r.margin = margin;
  r.proved = r.p_min_eigenvalue > 0.0 && r.margin > 0.0;
  if (r.proved) {
    r.status = "proved";
  } else {
    r.status = cand.solution.found_none ? "no_common_p" : "proof_failed";
    r.reason = cand.solution.found_none ? "the SDP solver found no common P (" + cand.solution.status + ")"
               : !(r.p_min_eigenvalue > 0.0)
                   ? "P could not be proved positive definite"
                   : "vertex " + std::to_string(r.worst_vertex) + ": F^T P + P F + Q could not be proved negative definite";
  }
  return r;
}

void require_affine(const expr::Expr& e, int num_params, const std::string& what) {
  bool affine = expr::is_smooth(e) && !expr::has_discontinuity(e);
  for (int i = 0; affine && i < num_params; ++i)
    affine = expr::differentiate(e, i).is_constant_expression();
  for (int i = num_params; affine && i <= e.max_variable_index(); ++i) affine = !e.depends_on(i);
  if (!affine) throw std::invalid_argument(what + ": not affine in the parameters (" + expr::to_string(e) + ")");
}

std::vector<IntervalMatrix> affine_vertices(const ExprMatrix& m, const std::vector<Interval>& box,
                                            const std::string& name) {
  const int np = static_cast<int>(box.size());
  if (np > 24) throw std::invalid_argument("params: too many parameters for vertex enumeration (at most 24)");
  const Eigen::Index rows = static_cast<Eigen::Index>(m.size());
  const Eigen::Index cols = rows == 0 ? 0 : static_cast<Eigen::Index>(m.front().size());
  std::vector<expr::Expr> outputs;
  for (const auto& row : m) outputs.insert(outputs.end(), row.begin(), row.end());
  const expr::Tape tape = expr::Tape::compile(outputs, np);
  std::vector<IntervalMatrix> out;
  const std::size_t count = std::size_t{1} << np;
  std::vector<Interval> point(np);
  for (std::size_t v = 0; v < count; ++v) {
    for (int i = 0; i < np; ++i) point[i] = Interval(((v >> i) & 1u) ? box[i].upper() : box[i].lower());
    const std::vector<Interval> values = expr::evaluate_intervals(tape, point);
    IntervalMatrix x(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) {
        const Interval& y = values[static_cast<std::size_t>(i * cols + j)];
        if (is_empty(y) || !is_bounded(y))
          throw std::invalid_argument(name + "[" + std::to_string(i) + "][" + std::to_string(j) +
                                      "]: not finite at a vertex");
        x(i, j) = y;
      }
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace sliver
