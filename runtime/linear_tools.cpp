#include "runtime/linear_tools.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "numerics/eigen_interval.hpp"
#include "numerics/rounding.hpp"

#include "synthesis/lyapunov.hpp"
#include "synthesis/robust_lyapunov.hpp"

namespace sliver::runtime {

Eigen::Matrix2d motor_A(double alpha) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, alpha;
  return a;
}

Eigen::Vector2d motor_B(double beta) { return Eigen::Vector2d(0.0, beta); }

Eigen::Vector2d place_motor_feedback(double alpha, double beta, double p1, double p2) {
  return Eigen::Vector2d(p1 * p2 / beta, (alpha - (p1 + p2)) / beta);
}

Eigen::Vector2d place_motor_observer(double alpha, double p1, double p2) {
  const double l1 = alpha - (p1 + p2);
  return Eigen::Vector2d(l1, p1 * p2 + l1 * alpha);
}

Eigen::Matrix3d motor_eso_A(double alpha, double beta) {
  Eigen::Matrix3d a;
  a << 0.0, 1.0, 0.0, 0.0, alpha, beta, 0.0, 0.0, 0.0;
  return a;
}

Eigen::Vector3d motor_eso_B(double beta) { return Eigen::Vector3d(0.0, beta, 0.0); }

Eigen::Vector3d place_motor_eso(double alpha, double beta, double pole) {
  // det(sI − (A − LC)) = s³ + (l1 − α) s² + (l2 − α l1) s + β l3 = (s − pole)³.
  const double p = -pole;
  const double l1 = 3.0 * p + alpha;
  return Eigen::Vector3d(l1, 3.0 * p * p + alpha * l1, p * p * p / beta);
}

Eigen::MatrixXd lyapunov_AtP_PA(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) throw std::invalid_argument("Lyapunov: sizes differ");
  // Exact symmetry matters downstream (verify specs reject an asymmetric P).
  const Eigen::MatrixXd P = solve_lyapunov(A, Q, LyapunovForm::AtP_PA).P;  // throws std::invalid_argument
  return 0.5 * (P + P.transpose());
}

Interval ito_trace_term(const Eigen::MatrixXd& G, const Eigen::MatrixXd& P) {
  UpwardRounding up;  // the sum is an enclosure: outward rounding
  Interval sum(0.0);
  for (Eigen::Index c = 0; c < G.cols(); ++c)
    for (Eigen::Index i = 0; i < G.rows(); ++i)
      for (Eigen::Index j = 0; j < G.rows(); ++j) sum += Interval(G(i, c)) * P(i, j) * G(j, c);
  return sum * 0.5;
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::Matrix2d motor_robust_lyapunov(const Eigen::Vector2d& k, double alo, double ahi, double blo, double bhi) {
  std::vector<Eigen::MatrixXd> vertices;
  for (double a : {alo, ahi})
    for (double b : {blo, bhi}) vertices.push_back(motor_A(a) - motor_B(b) * k.transpose());
  RobustLyapunovProblem problem;
  problem.a = point_vertices(vertices);  // Q empty: the identity
  const RobustLyapunovResult r = robust_lyapunov(problem);
  if (!r.proved) throw std::invalid_argument("no common Lyapunov matrix proved for the parameter box: " + r.reason);
  return r.p;  // exactly symmetric
}

}  // namespace sliver::runtime
