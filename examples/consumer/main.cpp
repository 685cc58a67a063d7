// Uses an installed sliver: encloses x (1 - x) over [0, 1], certifies the mean-square stability of
// dx = -x dt + p x dw for |p| <= 1.41 (V = x^2/2), and solves a 2x2 Lyapunov equation with a
// verified enclosure. Exits 0 when all three come out as expected.
#include <sliver/numerics/decimal.hpp>
#include <sliver/numerics/interval.hpp>
#include <sliver/numerics/json_decimal.hpp>
#include <sliver/synthesis/lyapunov.hpp>
#include <sliver/verify/branch_and_bound.hpp>
#include <sliver/verify/spec_json.hpp>

#include <iostream>

int main() {
  using namespace sliver;
  Interval y;
  {
    UpwardRounding up;
    const Interval x(0.0, 1.0);
    y = x * (1.0 - x);
  }
  std::cout << "x (1 - x) over [0, 1] in " << format_interval(y) << "\n";
  if (!(y.lower() <= 0.0 && y.upper() >= 0.25)) return 1;

  const verify::ItoProblem problem = verify::problem_from_json(parse_json_keeping_decimals(R"({
    "states": {"x": [-1, 1]}, "exclude": {"x": [-0.01, 0.01]}, "params": {"p": [-1.41, 1.41]},
    "drift": ["-x"], "diffusion": [["p*x"]], "V": "x^2/2", "min_width": 1e-3})"));
  verify::CertifyOptions options;
  options.quiet = true;
  const verify::CertifyResult r =
      verify::certify_ito_condition(problem, verify::compile_condition(problem), options);
  std::cout << "Ito example for |p| <= 1.41: " << verify::to_string(r.status) << "\n";
  if (r.status != verify::CertificateStatus::proved) return 1;

  Eigen::MatrixXd a(2, 2), q = Eigen::MatrixXd::Identity(2, 2);
  a << 0, 1, -2, -3;
  const LyapunovResult l = solve_lyapunov(a, q, LyapunovForm::AtP_PA);
  std::cout << "Lyapunov P verified: " << (l.verified ? "yes" : "no") << ", P(0,0) = " << format_double(l.P(0, 0)) << "\n";
  return l.verified ? 0 : 1;
}
