// The C++ side of python/bench/bench_overhead.py: the work of one sliver.verify call done in
// process without Python (built-in spec loaded, parsed, compiled, certified on one thread, result
// written as JSON), repeated; prints {"median_seconds": ..., "runs": N} for the named built-in spec.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "app/builtin_specs.hpp"
#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/result_json.hpp"
#include "verify/spec_json.hpp"

int main(int argc, char** argv) {
  using namespace sliver;
  const std::string name = argc > 1 ? argv[1] : "vanderpol";
  const int runs = argc > 2 ? std::max(1, std::stoi(argv[2])) : 50;
  std::vector<double> seconds;
  std::size_t sink = 0;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const verify::ItoProblem problem = verify::problem_from_json(app::load_spec("builtin:" + name));
    const verify::CompiledCondition condition = verify::compile_condition(problem);
    verify::CertifyOptions options;
    options.min_width = problem.min_width;
    options.threads = 1;
    options.quiet = true;
    const verify::CertifyResult r = verify::certify_ito_condition(problem, condition, options);
    sink += dump_json(verify::certify_result_json(problem, r), -1).size();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(seconds.begin(), seconds.begin() + runs / 2, seconds.end());
  std::printf("{\"median_seconds\": %s, \"runs\": %d, \"json_bytes\": %zu}\n",
              format_double(seconds[static_cast<std::size_t>(runs / 2)]).c_str(), runs, sink / static_cast<std::size_t>(runs));
  return 0;
}
