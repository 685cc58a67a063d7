// bench_verify: time to decide the built-in verify problems in-process (start-up and parsing not
// counted), boxes processed, with all enclosures versus the natural interval extension only, and with
// 1 versus 2 threads; the largest certified Van der Pol level c by bisection; the Itô paving; the
// scaling family bench/scaling/family_nN.json (N = 2..8 states): boxes, seconds per box, and the growth
// of the box count per added state (boxes(N) / boxes(N - 1)), on 1 and 2 threads; for N = 5, the box
// count and cost per box with each enclosure switched off; for N = 2, 4, 5 the same with the region
// contraction off, deciding only, or shrinking; and for N = 2, 4, 6 with the Taylor step's
// constraint multipliers off or on.
// Run: build/bench/bench_verify --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app/builtin_specs.hpp"
#include "verify/spec_json.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/paver.hpp"

using namespace sliver;

namespace {

struct Problem {
  verify::ItoProblem problem;
  verify::CompiledCondition condition;
};

Problem load(const std::string& text) {
  Problem p;
  p.problem = verify::problem_from_json(parse_json_keeping_decimals(text));
  p.condition = verify::compile_condition(p.problem);
  return p;
}

std::string vanderpol_at_level(const std::string& c) {
  std::string text = app::builtin_spec_text("vanderpol");
  const std::string from = "x2^2 - 2\"";
  text.replace(text.find(from), from.size(), "x2^2 - " + c + "\"");
  return text;
}

void certify(benchmark::State& state, const std::string& text, verify::EnclosureOptions enclosure, int threads,
             verify::RegionContraction contraction = verify::RegionContraction::shrink) {
  const Problem p = load(text);
  verify::CertifyOptions o;
  o.contraction = contraction;
  o.min_width = p.problem.min_width;
  o.quiet = true;
  o.threads = threads;
  o.enclosure = enclosure;
  verify::CertifyResult r;
  for (auto _ : state) {
    r = verify::certify_ito_condition(p.problem, p.condition, o);
    benchmark::DoNotOptimize(r.boxes.proved);
  }
  const double boxes = static_cast<double>(r.boxes.proved + r.boxes.refuted + r.boxes.undecided + r.boxes.discarded);
  state.counters["boxes"] = boxes;
  state.counters["proved"] = r.status == verify::CertificateStatus::proved ? 1 : 0;
  state.counters["boxes_per_s"] = benchmark::Counter(boxes, benchmark::Counter::kIsIterationInvariantRate);
}

void certify(benchmark::State& state, const std::string& text, bool natural_only, int threads) {
  certify(state, text, natural_only ? verify::EnclosureOptions::natural_only() : verify::EnclosureOptions{}, threads);
}

void BM_VanDerPol_c2(benchmark::State& s) { certify(s, app::builtin_spec_text("vanderpol"), false, 1); }
void BM_VanDerPol_c2_natural(benchmark::State& s) { certify(s, app::builtin_spec_text("vanderpol"), true, 1); }
void BM_VanDerPol_c2_2threads(benchmark::State& s) { certify(s, app::builtin_spec_text("vanderpol"), false, 2); }
void BM_ItoScalar(benchmark::State& s) { certify(s, app::builtin_spec_text("ito-scalar"), false, 1); }
void BM_ItoScalar_natural(benchmark::State& s) { certify(s, app::builtin_spec_text("ito-scalar"), true, 1); }
void BM_MotorRig(benchmark::State& s) { certify(s, app::builtin_spec_text("motor-rig"), false, 1); }
void BM_MotorRig_natural(benchmark::State& s) { certify(s, app::builtin_spec_text("motor-rig"), true, 1); }
void BM_MotorRig_2threads(benchmark::State& s) { certify(s, app::builtin_spec_text("motor-rig"), false, 2); }

// Largest level c with {V <= c} certified, by bisection on [2, 2.4] to 1e-7 (tangency at 2.3044775650).
void BM_VanDerPol_largest_c(benchmark::State& state) {
  double best = 0;
  for (auto _ : state) {
    double lo = 2.0, hi = 2.4;
    while (hi - lo > 1e-7) {
      const double mid = 0.5 * (lo + hi);
      char text[64];
      std::snprintf(text, sizeof text, "%.9f", mid);
      const Problem p = load(vanderpol_at_level(text));
      verify::CertifyOptions o;
      o.min_width = 1e-6;
      o.max_boxes = 200000;
      o.quiet = true;
      o.threads = 1;
      const auto r = verify::certify_ito_condition(p.problem, p.condition, o);
      (r.status == verify::CertificateStatus::proved ? lo : hi) = mid;
    }
    best = lo;
  }
  state.counters["certified_c"] = best;
}

std::string family_text(int n) {
  const std::string path = std::string(SLIVER_SOURCE_DIR) + "/bench/scaling/family_n" + std::to_string(n) + ".json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bench_verify: cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Box counts by N (they do not depend on the thread count), for the growth factor.
std::map<int, double>& family_boxes() {
  static std::map<int, double> boxes;
  return boxes;
}

void BM_Family(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  certify(state, family_text(n), false, threads);
  const double boxes = state.counters["boxes"];
  state.counters["s_per_box"] = benchmark::Counter(boxes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  family_boxes()[n] = boxes;
  if (auto it = family_boxes().find(n - 1); it != family_boxes().end() && it->second > 0)
    state.counters["growth"] = boxes / it->second;
}

// What each enclosure buys: family n = range(0) on one thread with the affine step (range(1) bit 0)
// and the mean-value form (bit 1) switched on or off; the natural extension is always on.
void BM_Family_enclosures(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto mask = state.range(1);
  certify(state, family_text(n), verify::EnclosureOptions{(mask & 1) != 0, (mask & 2) != 0}, 1);
  state.counters["s_per_box"] =
      benchmark::Counter(state.counters["boxes"], benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// What the region contraction buys: family n = range(0) on one thread with it off (range(1) = 0),
// deciding only (1) or also shrinking the box the condition is evaluated on (2, the default).
void BM_Family_contraction(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto mode = static_cast<verify::RegionContraction>(state.range(1));
  certify(state, family_text(n), verify::EnclosureOptions{}, 1, mode);
  state.counters["s_per_box"] =
      benchmark::Counter(state.counters["boxes"], benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// What the Taylor step's constraint multipliers buy: family n = range(0) on one thread with them
// off (range(1) = 0) or on (1, the default).
void BM_Family_multipliers(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  verify::EnclosureOptions enclosure;
  enclosure.multipliers = state.range(1) != 0;
  certify(state, family_text(n), enclosure, 1);
  state.counters["s_per_box"] =
      benchmark::Counter(state.counters["boxes"], benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ItoPaving_1e4(benchmark::State& state) {
  const Problem p = load(app::builtin_spec_text("ito-scalar-pave"));
  verify::PaveOptions o;
  o.paved = {1};
  o.tolerance = 1e-4;
  o.quiet = true;
  o.threads = 1;
  verify::PaveResult r;
  for (auto _ : state) {
    r = verify::pave_parameters(p.problem, p.condition, o);
    benchmark::DoNotOptimize(r.certified);
  }
  state.counters["boxes"] = static_cast<double>(r.boxes.size());
  state.counters["certified"] = static_cast<double>(r.certified);
}

}  // namespace

BENCHMARK(BM_VanDerPol_c2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VanDerPol_c2_natural)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VanDerPol_c2_2threads)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ItoScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ItoScalar_natural)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotorRig)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotorRig_natural)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotorRig_2threads)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ItoPaving_1e4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VanDerPol_largest_c)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Family)->ArgNames({"n", "threads"})->ArgsProduct({{2, 3, 4, 5, 6}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Family)->ArgNames({"n", "threads"})->ArgsProduct({{7, 8}, {1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Family_enclosures)->ArgNames({"n", "affine_centered"})->ArgsProduct({{5}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Family_contraction)->ArgNames({"n", "contraction"})->ArgsProduct({{2, 4, 5}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Family_multipliers)->ArgNames({"n", "multipliers"})->ArgsProduct({{2, 4, 6}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
