// bench_synthesis: Lyapunov A^T P + P A + Q = 0 for n = 10, 50, 100 (random stable A, Q = L L^T + I):
//   * LyapunovFloat:    sliver's Bartels-Stewart float solve (solve_lyapunov_float),
//   * SB03MD:           SLICOT's SB03MD (Debian libslicot-dev, Fortran, reference BLAS/LAPACK),
//                       same data, same run (DICO='C', JOB='X', FACT='N', TRANA='N': A^T X + X A = scale C),
//   * LyapunovVerified: the full solve_lyapunov (float solve + verified enclosure + P > 0 proof);
//                       its ratio to LyapunovFloat is the enclosure's cost as a multiple of the float solve.
//   * RobustLyapunov:   synth robust-lyap's library call (SDP by DSDP + interval proof at every vertex)
//                       for n = 10 with 4 affine parameters (16 vertices): arg 0 plain common P,
//                       1 state feedback (m = 2), 2 observer gain H_p (p = 2). Each run must prove.
// Run: build/bench/bench_synthesis --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>
#include <stdexcept>
#include <vector>

#include "synthesis/lyapunov.hpp"
#include "synthesis/robust_lyapunov.hpp"

extern "C" void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
                        double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
                        double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
                        double* dwork, const int* ldwork, int* info, std::size_t, std::size_t, std::size_t,
                        std::size_t);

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

void SB03MD(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Problem p = problem(n);
  const int ldwork = 2 * n * n + 3 * n + 64;
  std::vector<double> a(static_cast<size_t>(n) * n), u(static_cast<size_t>(n) * n), c(a.size()), wr(n), wi(n),
      dwork(static_cast<size_t>(ldwork));
  std::vector<int> iwork(static_cast<size_t>(n) * n + 1);
  for (auto _ : state) {
    Eigen::Map<Eigen::MatrixXd>(a.data(), n, n) = p.a;
    Eigen::Map<Eigen::MatrixXd>(c.data(), n, n) = -p.q;
    double scale = 0, sep = 0, ferr = 0;
    int info = 0;
    // TRANA = 'N': op(A) = A, the equation op(A)^T X + X op(A) = scale C is sliver's AtP_PA form.
    sb03md_("C", "X", "N", "N", &n, a.data(), &n, u.data(), &n, c.data(), &n, &scale, &sep, &ferr, wr.data(),
            wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
    if (info != 0) state.SkipWithError("SB03MD failed");
    benchmark::DoNotOptimize(c.data());
  }
  // Cross-check against sliver's float solve (relative difference).
  const Eigen::MatrixXd x = Eigen::Map<Eigen::MatrixXd>(c.data(), n, n);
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

BENCHMARK(LyapunovFloat)->Arg(10)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(SB03MD)->Arg(10)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(LyapunovVerified)->Arg(10)->Arg(50)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(RobustLyapunov)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
