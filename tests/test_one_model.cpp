// One model for the simulator and the verifier; states keep their written order on every path.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "numerics/json_input.hpp"
#include "plants/model_scalar.hpp"
#include "plants/motor_rig.hpp"
#include "runtime/builtin_problems.hpp"
#include "runtime/certificate.hpp"
#include "runtime/scenario.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/spec_json.hpp"

using namespace sliver;
using nlohmann::json;

namespace {

json sf_scenario(double process_noise) {
  return {{"plant", {{"name", "motor-rig"}, {"process_noise", process_noise}}},
          {"law", {{"name", "state-feedback"}, {"k", {4.090909090909091, 0.5309090909090909}}, {"q", {0.1, 0.1}}}},
          {"Ts", 1e-3},
          {"horizon", 1.0},
          {"seed", 1}};
}

verify::CertifyResult certify(const verify::ItoProblem& p, std::size_t boxes = 200000) {
  verify::CertifyOptions o;
  o.min_width = p.min_width;
  o.max_boxes = boxes;
  o.quiet = true;
  return verify::certify_ito_condition(p, verify::compile_condition(p), o);
}

}  // namespace

TEST_CASE("exact_text: a double enters an expression as itself", "[model]") {
  for (double v : {0.1, -1.0 / 3.0, 4.090909090909091, 3.0, -2.0, 1e-300, 0.5}) {
    const expr::Expr c = plants::exact_constant(v);
    REQUIRE(c.is_constant());
    CHECK(c.constant_info().enclosure.lower() == v);
    CHECK(c.constant_info().enclosure.upper() == v);
    // to_string parses back to the same node.
    CHECK(expr::parse_expression(expr::to_string(c), {}) == c);
  }
  plants::SymbolTable<expr::Expr> symbols;
  const expr::Expr k = symbols("k", 0.1);
  CHECK(symbols("k", 0.1) == k);
  CHECK_THROWS(symbols("k", 0.2));
  CHECK(symbols.constants().at("k") == plants::exact_text(0.1));
}

TEST_CASE("one model: the double and the symbolic instance of the rig agree", "[model]") {
  const plants::MotorRigParams p;
  const double x[2] = {0.3, -1.7};
  double dx[2];
  plants::motor_rig_drift(p, x, 0.8, dx);
  plants::SymbolTable<expr::Expr> s;
  const auto f = plants::motor_rig_drift(s("a", p.alpha()), s("b", p.beta()), s("f", p.static_friction),
                                         {s("x1", x[0]), s("x2", x[1])}, s("u", 0.8));
  // Every symbol bound to its exact double: the expression's enclosure contains the double result.
  const expr::Expr e = expr::parse_expression(expr::to_string(f[1]), {}, s.constants());
  const Interval v = expr::constant_enclosure(e);
  CHECK(v.lower() <= dx[1]);
  CHECK(dx[1] <= v.upper());
  CHECK(v.upper() - v.lower() < 1e-12);
}

TEST_CASE("one model: one plant parameter changes the simulation and the verifier's problem", "[model]") {
  const runtime::Scenario a = runtime::build_scenario(sf_scenario(0.05));
  const runtime::Scenario b = runtime::build_scenario(sf_scenario(3.0));
  const auto ra = runtime::simulate(*a.plant, *a.controller, {}, a.options);
  const auto rb = runtime::simulate(*b.plant, *b.controller, {}, b.options);
  CHECK(ra.metrics.rms_tracking_error != rb.metrics.rms_tracking_error);
  const runtime::LoopProblem la = a.certificate(), lb = b.certificate();
  CHECK(la.problem.constants.at("g") != lb.problem.constants.at("g"));
  CHECK(la.problem.constants.at("g") == plants::exact_text(0.05));
  const auto ca = runtime::certify_loop(la, {200000, 0, {}});
  const auto cb = runtime::certify_loop(lb, {200000, 0, {}});
  CHECK(ca.result.status == verify::CertificateStatus::proved);
  CHECK(cb.result.status != verify::CertificateStatus::proved);
}

TEST_CASE("state order: phi, omega gets the verdict of x1, x2 on every path", "[model]") {
  const char* xs = R"json({"states": {"x1": [-1, 1], "x2": [-2, 2]}, "exclude": {"x1": [-0.05, 0.05], "x2": [-0.05, 0.05]},
    "params": {"alpha": [-1.5, 4.5], "beta": [30, 90]}, "constants": {"k1": 1, "k2": 1},
    "drift": ["x2", "alpha*x2 - beta*(k1*x1 + k2*x2)"],
    "P": [[1.01372, 0.0125], [0.0125, 0.013312]], "q": [0.005, 0.005]})json";
  // Alphabetical order (omega < phi) differs from the written order.
  const char* named = R"json({"states": {"phi": [-1, 1], "omega": [-2, 2]}, "exclude": {"phi": [-0.05, 0.05], "omega": [-0.05, 0.05]},
    "params": {"alpha": [-1.5, 4.5], "beta": [30, 90]}, "constants": {"k1": 1, "k2": 1},
    "drift": ["omega", "alpha*omega - beta*(k1*phi + k2*omega)"],
    "P": [[1.01372, 0.0125], [0.0125, 0.013312]], "q": [0.005, 0.005]})json";
  const auto reference = certify(verify::problem_from_json(parse_json_keeping_decimals(xs)));
  REQUIRE(reference.status == verify::CertificateStatus::proved);
  auto same = [&](const verify::CertifyResult& r) {
    CHECK(r.status == reference.status);
    CHECK(r.boxes.proved == reference.boxes.proved);
    CHECK(r.boxes.discarded == reference.boxes.discarded);
  };
  // 1. JSON spec.
  const verify::ItoProblem from_json = verify::problem_from_json(parse_json_keeping_decimals(named));
  CHECK(from_json.states[0].name == "phi");
  same(certify(from_json));
  // 2. In-process model with the same names.
  runtime::MotorRigRegulationSpec spec;
  spec.names = {"phi", "omega"};
  const verify::ItoProblem model = runtime::motor_rig_regulation_problem(spec);
  CHECK(model.states[0].name == "phi");
  same(certify(model));
  // 3. The certificate file written and read back.
  const std::string text = dump_json(verify::problem_to_json(model), 2);
  CHECK(text.find("\"phi\"") < text.find("\"omega\""));
  const verify::ItoProblem back = verify::problem_from_json(parse_json_keeping_decimals(text));
  CHECK(back.drift == model.drift);
  CHECK(back.constants == model.constants);
  CHECK(back.lyapunov_matrix.size() == 2);
  same(certify(back));
  // The test can fail: pairing the drift with the states in alphabetical order certifies a different
  // system, which is not proved.
  verify::ItoProblem swapped = from_json;
  std::swap(swapped.states[0], swapped.states[1]);
  std::swap(swapped.exclude[0], swapped.exclude[1]);
  CHECK(certify(swapped, 20000).status != verify::CertificateStatus::proved);
}

TEST_CASE("problem_to_json round-trips a generated problem", "[model]") {
  const runtime::LoopProblem loop = runtime::build_scenario(sf_scenario(0.05)).certificate();
  const verify::ItoProblem& p = loop.problem;
  const verify::ItoProblem q = verify::problem_from_json(parse_json_keeping_decimals(runtime::certificate_file_text(loop)));
  REQUIRE(q.states.size() == p.states.size());
  for (std::size_t i = 0; i < p.states.size(); ++i) {
    CHECK(q.states[i].name == p.states[i].name);
    CHECK(q.states[i].outer.lower() == p.states[i].outer.lower());
    CHECK(q.states[i].outer.upper() == p.states[i].outer.upper());
    CHECK(q.exclude[i].interior.lower() == p.exclude[i].interior.lower());
    CHECK(q.exclude[i].interior.upper() == p.exclude[i].interior.upper());
  }
  REQUIRE(q.params.size() == p.params.size());
  for (std::size_t i = 0; i < p.params.size(); ++i) {
    CHECK(q.params[i].name == p.params[i].name);
    CHECK(q.params[i].outer.upper() == p.params[i].outer.upper());
  }
  CHECK(q.drift == p.drift);
  CHECK(q.diffusion == p.diffusion);
  CHECK(q.constraints == p.constraints);
  CHECK(q.min_width == p.min_width);
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      CHECK(enclose_decimal(q.lyapunov_matrix[i][j]).lower() == enclose_decimal(p.lyapunov_matrix[i][j]).lower());
}
