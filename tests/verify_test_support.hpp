// Shared by the verifier's tests: a spec read and compiled, quiet options, and the condition F at a
// point in 256-bit MPFR (a reference value to re-check proofs and witnesses, not a bound).
#pragma once

#include <string>
#include <vector>

#include "numerics/mpfr_scalar.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/spec_json.hpp"

namespace sliver_test {

using namespace sliver;
using namespace sliver::verify;

struct Loaded {
  ItoProblem problem;
  CompiledCondition condition;
};

Loaded load(const std::string& json_text) {
  Loaded l;
  l.problem = verify::problem_from_json(parse_json_keeping_decimals(json_text));
  l.condition = compile_condition(l.problem);
  return l;
}

CertifyOptions quiet_options(double min_width) {
  CertifyOptions o;
  o.min_width = min_width;
  o.quiet = true;
  return o;
}

double reference_value(const CompiledCondition& c, const std::vector<double>& point) {
  MpfrPrecision precision(256);
  std::vector<MpfrFloat> in(point.begin(), point.end());
  const std::vector<MpfrFloat> out = c.value.evaluate(in);
  return out[0].convert_to<double>();
}

}  // namespace sliver_test
