// Paper 000, scalar Itô example: dx = -x dt + p x dw with V = x^2/2 gives L V = -x^2 (1 - p^2/2), so the
// origin is mean-square stable exactly for p in (-sqrt 2, sqrt 2) ("noise can destabilise").
// Check: paving p over [-2, 2] (x in [-10, 10] minus (-0.01, 0.01)) to width 1e-4 certifies no box that
// reaches |p| >= sqrt 2, refutes for the whole box only boxes with |p| >= sqrt 2, and certifies up to
// within 2e-4 of +-sqrt 2. Exit code 0 when the claim is reproduced.
#include <cmath>
#include <cstdio>

#include "numerics/decimal.hpp"
#include "verify/paver.hpp"

using namespace sliver;
using namespace sliver::verify;

namespace {

VariableRange range(const char* name, const char* lo, const char* hi) {
  VariableRange r;
  r.name = name;
  r.outer = Interval(decimal_lower(lo), decimal_upper(hi), true);
  r.inner = Interval(decimal_upper(lo), decimal_lower(hi), true);
  return r;
}

}  // namespace

int main() {
  ItoProblem problem;
  problem.states = {range("x", "-10", "10")};
  problem.params = {range("p", "-2", "2")};
  ExcludeRange exclude;
  exclude.interior = Interval(decimal_upper("-0.01"), decimal_lower("0.01"), true);
  exclude.outer = Interval(decimal_lower("-0.01"), decimal_upper("0.01"), true);
  problem.exclude = {exclude};
  problem.drift = {"-x"};
  problem.diffusion = {{"p*x"}};
  problem.lyapunov = "0.5*x^2";
  const CompiledCondition condition = compile_condition(problem);

  PaveOptions options;
  options.paved = {1};
  options.tolerance = 1e-4;
  options.quiet = true;
  const PaveResult result = pave_parameters(problem, condition, options);

  const double root2 = std::sqrt(2.0);  // below sqrt 2 by less than an ulp; the checks allow for it
  double lo = kInf, hi = -kInf;
  bool ok = true;
  for (const PavedBox& b : result.boxes) {
    const Interval& p = b.box[0];
    if (b.cls == PaveClass::certified) {
      if (!(p.upper() < root2 && p.lower() > -root2)) {
        std::printf("FAIL: certified box [%.17g, %.17g] reaches |p| >= sqrt 2\n", p.lower(), p.upper());
        ok = false;
      }
      lo = std::min(lo, p.lower());
      hi = std::max(hi, p.upper());
    }
    if (b.cls == PaveClass::refuted && b.witness_for_whole_box && p.lower() < root2 && p.upper() > -root2) {
      std::printf("FAIL: box [%.17g, %.17g] refuted as a whole inside (-sqrt 2, sqrt 2)\n", p.lower(), p.upper());
      ok = false;
    }
  }
  if (!(hi > root2 - 2e-4 && lo < -root2 + 2e-4)) {
    std::printf("FAIL: certified hull [%.17g, %.17g] stops short of +-sqrt 2\n", lo, hi);
    ok = false;
  }
  std::printf("Itô scalar threshold: certified p in [%s, %s] (sqrt 2 = 1.41421356...), %zu boxes: %zu certified, "
              "%zu refuted, %zu undecided -> %s\n",
              format_double(lo).c_str(), format_double(hi).c_str(), result.boxes.size(), result.certified,
              result.refuted, result.undecided, ok ? "claim reproduced" : "CLAIM NOT REPRODUCED");
  return ok ? 0 : 1;
}
