// bench_synthesis: Lyapunov A^T P + P A + Q = 0 for n = 10, 20, 50, 100, 200 (random stable A,
// Q = L L^T + I) and the CARE A^T X + X A - X B R^-1 B^T X + Q = 0 for n = 20, 50 (m = n/2):
//   * LyapunovFloat:    sliver's Bartels-Stewart float solve (solve_lyapunov_float),
//   * SB03MD:           SLICOT's SB03MD (Debian libslicot-dev, Fortran, with whatever BLAS/LAPACK
//                       the system provides), same data, same run (DICO='C', JOB='X', FACT='N',
//                       TRANA='N': A^T X + X A = scale C),
//   * CareFloat:        sliver's float CARE (solve_care_float), A = N(0,1)/sqrt(n), B = N(0,1),
//                       Q = I, R = 2 I,
//   * SB02MD:           SLICOT's SB02MD on the same data (DICO='C', SCAL='G', SORT='S'; G = B R^-1 B^T
//                       formed inside the timed loop, as sliver forms it),
//   * CareVerified:     the full solve_care (float solve + enclosure + stabilizing and X > 0 proofs),
//   * LyapunovVerified: the full solve_lyapunov (float solve + verified enclosure + P > 0 proof);
//                       its ratio to LyapunovFloat is the enclosure's cost as a multiple of the float solve.
//   * RobustLyapunov:   synth robust-lyap's library call (SDP by DSDP + interval proof at every vertex)
//                       for n = 10 with 4 affine parameters (16 vertices): arg 0 plain common P,
//                       1 state feedback (m = 2), 2 observer gain H_p (p = 2). Each run must prove.
// Run: build/bench/bench_synthesis --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// After the benchmarks it prints the same-run ratios sliver / SLICOT: each solver timed 5 times
// (thread CPU time), interleaved (sliver, SLICOT, sliver, ...), the medians divided (--ratios_only: just this table),
// then the CARE enclosures' entrywise relative width and closed-loop condition estimate.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "synthesis/lyapunov.hpp"
#include "synthesis/riccati.hpp"
#include "synthesis/robust_lyapunov.hpp"

extern "C" void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
                        double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
                        double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
                        double* dwork, const int* ldwork, int* info, std::size_t, std::size_t, std::size_t,
                        std::size_t);
extern "C" void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal, const char* sort,
                        const int* n, double* a, const int* lda, double* g, const int* ldg, double* q,
                        const int* ldq, double* rcond, double* wr, double* wi, double* s, const int* lds,
                        double* u, const int* ldu, int* iwork, double* dwork, const int* ldwork, int* bwork,
                        int* info, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);

namespace {

struct Problem {
  Eigen::MatrixXd a, q;
};

Problem problem(int n) {
  std::mt19937 gen(static_cast<unsigned>(n));
  std::normal_distribution<double> d;
  Problem p{Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, n)};
  Eigen::MatrixXd l(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      p.a(i, j) = d(gen) / std::sqrt(double(n));
      l(i, j) = d(gen);
    }
  p.a -= 2.0 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd q = l * l.transpose() + Eigen::MatrixXd::Identity(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.q(i, j) = 0.5 * (q(i, j) + q(j, i));
  return p;
}

void LyapunovFloat(benchmark::State& state) {
  const Problem p = problem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Eigen::MatrixXd x = sliver::solve_lyapunov_float(p.a, p.q, sliver::LyapunovForm::AtP_PA);
    benchmark::DoNotOptimize(x.data());
  }
}

// SB03MD with its workspace (allocated once, outside the timed calls).
struct Sb03md {
  int n, ldwork;
  std::vector<double> a, u, c, wr, wi, dwork;
  std::vector<int> iwork;
  explicit Sb03md(int n_)
      : n(n_), ldwork(2 * n * n + 3 * n + 64), a(static_cast<size_t>(n) * n), u(a.size()), c(a.size()), wr(n),
        wi(n), dwork(static_cast<size_t>(ldwork)), iwork(static_cast<size_t>(n) * n + 1) {}
  int solve(const Problem& p) {
    Eigen::Map<Eigen::MatrixXd>(a.data(), n, n) = p.a;
    Eigen::Map<Eigen::MatrixXd>(c.data(), n, n) = -p.q;
    double scale = 0, sep = 0, ferr = 0;
    int info = 0;
    // TRANA = 'N': op(A) = A, the equation op(A)^T X + X op(A) = scale C is sliver's AtP_PA form.
    sb03md_("C", "X", "N", "N", &n, a.data(), &n, u.data(), &n, c.data(), &n, &scale, &sep, &ferr, wr.data(),
            wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
    benchmark::DoNotOptimize(c.data());
    return info;
  }
};

void SB03MD(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem p = problem(n);
  Sb03md slicot(n);
  for (auto _ : state)
    if (slicot.solve(p) != 0) state.SkipWithError("SB03MD failed");
  // Cross-check against sliver's float solve (relative difference).
  const Eigen::MatrixXd x = Eigen::Map<Eigen::MatrixXd>(slicot.c.data(), n, n);
  const Eigen::MatrixXd ours = sliver::solve_lyapunov_float(p.a, p.q, sliver::LyapunovForm::AtP_PA);
  state.counters["rel_diff_vs_sliver"] = (x - ours).norm() / ours.norm();
}

void LyapunovVerified(benchmark::State& state) {
  const Problem p = problem(static_cast<int>(state.range(0)));
  double width = 0, residual = 0;
  bool verified = true;
  for (auto _ : state) {
    const sliver::LyapunovResult r = sliver::solve_lyapunov(p.a, p.q, sliver::LyapunovForm::AtP_PA);
    verified = verified && r.verified && r.positive_definite == sliver::Certainty::proved;
    width = r.max_rel_width;
    residual = r.residual;
    benchmark::DoNotOptimize(r.enclosure.data());
  }
  if (!verified) state.SkipWithError("not verified");
  state.counters["max_rel_width"] = width;
  state.counters["residual"] = residual;
}

struct CareProblem {
  Eigen::MatrixXd a, b, q, r;
};

CareProblem care_problem(int n) {
  const int m = n / 2;
  std::mt19937 gen(static_cast<unsigned>(100 + n));
  std::normal_distribution<double> d;
  CareProblem p{Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, m), Eigen::MatrixXd::Identity(n, n),
                2.0 * Eigen::MatrixXd::Identity(m, m)};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.a(i, j) = d(gen) / std::sqrt(double(n));
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) p.b(i, j) = d(gen);
  return p;
}

void CareFloat(benchmark::State& state) {
  const CareProblem p = care_problem(static_cast<int>(state.range(0)));
  double residual = 0;
  for (auto _ : state) {
    const sliver::CareResult r = sliver::solve_care_float(p.a, p.b, p.q, p.r);
    residual = r.residual;
    benchmark::DoNotOptimize(r.X.data());
  }
  state.counters["residual"] = residual;
}

// SB02MD with its workspace (allocated once); G = B R^-1 B^T is formed in each call.
struct Sb02md {
  int n, n2, ldwork;
  std::vector<double> a, g, q, wr, wi, s, u, dwork;
  std::vector<int> iwork, bwork;
  explicit Sb02md(int n_)
      : n(n_), n2(2 * n_), ldwork(6 * n_ + 64 * n2), a(static_cast<size_t>(n) * n), g(a.size()), q(a.size()),
        wr(n2), wi(n2), s(static_cast<size_t>(n2) * n2), u(s.size()), dwork(static_cast<size_t>(ldwork)),
        iwork(n2), bwork(n2) {}
  int solve(const CareProblem& p) {
    const Eigen::MatrixXd gm = p.b * p.r.llt().solve(p.b.transpose());
    Eigen::Map<Eigen::MatrixXd>(a.data(), n, n) = p.a;
    Eigen::Map<Eigen::MatrixXd>(g.data(), n, n) = gm;
    Eigen::Map<Eigen::MatrixXd>(q.data(), n, n) = p.q;
    double rcond = 0;
    int info = 0;
    sb02md_("C", "D", "U", "G", "S", &n, a.data(), &n, g.data(), &n, q.data(), &n, &rcond, wr.data(), wi.data(),
            s.data(), &n2, u.data(), &n2, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
    benchmark::DoNotOptimize(q.data());
    return info;
  }
};

void SB02MD(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const CareProblem p = care_problem(n);
  Sb02md slicot(n);
  for (auto _ : state)
    if (slicot.solve(p) != 0) state.SkipWithError("SB02MD failed");
  Eigen::MatrixXd x = Eigen::Map<Eigen::MatrixXd>(slicot.q.data(), n, n);
  x = x.triangularView<Eigen::Upper>();
  x += x.transpose().eval();
  x.diagonal() *= 0.5;
  const sliver::CareResult ours = sliver::solve_care_float(p.a, p.b, p.q, p.r);
  state.counters["rel_diff_vs_sliver"] = (x - ours.X).norm() / ours.X.norm();
}

void CareVerified(benchmark::State& state) {
  const CareProblem p = care_problem(static_cast<int>(state.range(0)));
  double width = 0, condition = 0;
  bool proved = true;
  for (auto _ : state) {
    const sliver::CareResult r = sliver::solve_care(p.a, p.b, p.q, p.r);
    proved = proved && r.verified && r.stabilizing == sliver::Certainty::proved &&
             r.positive_definite == sliver::Certainty::proved;
    width = r.max_rel_width;
    condition = r.lyapunov_condition;
    benchmark::DoNotOptimize(r.enclosure.data());
  }
  if (!proved) state.SkipWithError("not proved");
  state.counters["max_rel_width"] = width;
  state.counters["condition"] = condition;
}

}  // namespace

// A0 = -3 I + skew, A_k = 0.1 * random (k = 1..4), vertices A0 +- A_1 +- ... +- A_4.
sliver::RobustLyapunovProblem robust_problem(int variant) {
  const int n = 10;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = u(gen);
    return m;
  };
  const Eigen::MatrixXd r0 = random(n, n);
  const Eigen::MatrixXd a0 = -3.0 * Eigen::MatrixXd::Identity(n, n) + (r0 - r0.transpose());
  std::vector<Eigen::MatrixXd> ak;
  for (int k = 0; k < 4; ++k) ak.push_back(0.1 * random(n, n));
  std::vector<Eigen::MatrixXd> vertices;
  for (int v = 0; v < 16; ++v) {
    Eigen::MatrixXd a = a0;
    for (int k = 0; k < 4; ++k) a += ((v >> k) & 1 ? 1.0 : -1.0) * ak[k];
    vertices.push_back(a);
  }
  sliver::RobustLyapunovProblem p;
  p.a = sliver::point_vertices(vertices);
  if (variant == 1) p.b = sliver::point_vertices(std::vector<Eigen::MatrixXd>(16, random(n, 2)));
  if (variant == 2) p.c = sliver::point_vertices(std::vector<Eigen::MatrixXd>(16, random(2, n)));
  return p;
}

void RobustLyapunov(benchmark::State& state) {
  const sliver::RobustLyapunovProblem p = robust_problem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const sliver::RobustLyapunovResult r = sliver::robust_lyapunov(p);
    if (!r.proved) throw std::runtime_error("robust_lyapunov did not prove the benchmark family: " + r.reason);
    benchmark::DoNotOptimize(r.margin);
  }
}

BENCHMARK(LyapunovFloat)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(SB03MD)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(LyapunovVerified)->Arg(10)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(CareFloat)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(SB02MD)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(CareVerified)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(RobustLyapunov)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

namespace {

// Thread CPU time in seconds (the machine is shared: wall time would measure the other load).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Median of 5 CPU times (seconds) of each of two callables, interleaved; each time is of a batch of
// `reps` calls.
std::pair<double, double> interleaved_medians(const std::function<void()>& ours, const std::function<void()>& theirs,
                                              int reps) {
  std::vector<double> a, b;
  const auto time = [reps](const std::function<void()>& f) {
    const double t0 = cpu_seconds();
    for (int k = 0; k < reps; ++k) f();
    return (cpu_seconds() - t0) / reps;
  };
  ours();
  theirs();
  for (int k = 0; k < 5; ++k) {
    a.push_back(time(ours));
    b.push_back(time(theirs));
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return {a[2], b[2]};
}

void print_ratios() {
  std::printf("\nsame-run ratios (median of 5, interleaved, thread CPU time), sliver / SLICOT:\n");
  std::printf("%-22s %12s %12s %8s\n", "problem", "sliver [us]", "SLICOT [us]", "ratio");
  for (const int n : {10, 20, 50, 100, 200}) {
    const Problem p = problem(n);
    Sb03md slicot(n);
    const int reps = n <= 20 ? 200 : n <= 50 ? 20 : n <= 100 ? 4 : 1;
    const auto [ours, theirs] = interleaved_medians(
        [&] {
          Eigen::MatrixXd x = sliver::solve_lyapunov_float(p.a, p.q, sliver::LyapunovForm::AtP_PA);
          benchmark::DoNotOptimize(x.data());
        },
        [&] { slicot.solve(p); }, reps);
    std::printf("Lyapunov n=%-11d %12.1f %12.1f %8.2f\n", n, ours * 1e6, theirs * 1e6, ours / theirs);
  }
  for (const int n : {20, 50}) {
    const CareProblem p = care_problem(n);
    Sb02md slicot(n);
    const int reps = n <= 20 ? 20 : 4;
    const auto [ours, theirs] = interleaved_medians(
        [&] {
          const sliver::CareResult r = sliver::solve_care_float(p.a, p.b, p.q, p.r);
          benchmark::DoNotOptimize(r.X.data());
        },
        [&] { slicot.solve(p); }, reps);
    std::printf("CARE n=%d m=%-9d %12.1f %12.1f %8.2f\n", n, n / 2, ours * 1e6, theirs * 1e6, ours / theirs);
  }
  std::printf("\nCARE enclosures (solve_care): entrywise relative width, closed-loop Lyapunov condition estimate\n");
  for (const int n : {20, 50}) {
    const CareProblem p = care_problem(n);
    const sliver::CareResult r = sliver::solve_care(p.a, p.b, p.q, p.r);
    std::printf("CARE n=%d m=%-9d width %.3g, condition %.4g, stabilizing %s, X > 0 %s\n", n, n / 2, r.max_rel_width,
                r.lyapunov_condition, sliver::to_string(r.stabilizing), sliver::to_string(r.positive_definite));
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool ratios_only = false;
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--ratios_only") == 0) ratios_only = true;
  if (!ratios_only) {
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  }
  print_ratios();
  return 0;
}
