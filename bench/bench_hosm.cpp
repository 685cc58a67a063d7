// Higher-order sliding-mode benchmarks (plain chrono timing, best of 3 runs):
//  1. Super-twisting closed loop with a 5th-order robust exact differentiator (Taylor discretisation)
//     estimating S and its derivatives every sample, on the integrator chain Ṡ = u + sin t, through the
//     simulator (RK4, 4 substeps, rows not kept): controller steps per second. Target ≥ 1e5 steps/s.
//  2. The differentiator step alone, n = 5, both discretisations (ns per step).
//  3. The super-twisting certificate (k1 = 2, k2 = 1.5, L = 1): form search and verifier (ms).
// Build: add_executable(bench_hosm bench_hosm.cpp), linked to sliver_all.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "runtime/certificate.hpp"
#include "runtime/hosm_differentiator.hpp"
#include "runtime/law_super_twisting.hpp"
#include "runtime/plant_integrator_chain.hpp"
#include "runtime/super_twisting_certificate.hpp"

using namespace sliver::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Super-twisting on S with a 5th-order differentiator running on the measurement (its estimates are
// logged, as an observer of S's derivatives would be).
class SuperTwistingWithDifferentiator : public Controller {
 public:
  SuperTwistingWithDifferentiator() : d_(5, 2.0, DifferentiatorScheme::taylor) { p_.W = 1.1, p_.lambda = 1.5; }
  std::string name() const override { return "super-twisting+differentiator"; }
  double control(const StepInput& in) override {
    if (!started_) d_.reset(in.y[0]);
    started_ = true;
    d_.step(in.y[0], in.sample_time);
    const auto s = super_twisting_step(p_, u1_, in.y[0], in.sample_time);
    u1_ = s.u1_next;
    return s.u;
  }
  std::vector<std::string> log_names() const override { return {"z1"}; }
  void log_values(double* out) const override { out[0] = d_.z(1); }

 private:
  HosmDifferentiator d_;
  SuperTwistingParams p_;
  double u1_ = 0;
  bool started_ = false;
};

}  // namespace

int main() {
  {
    double best = 0;
    for (int rep = 0; rep < 3; ++rep) {
      sliver::plants::IntegratorChainParams cp;
      cp.order = 1;
      cp.amplitude = 1.0;
      IntegratorChainPlant plant(cp);
      SuperTwistingWithDifferentiator law;
      SimOptions o;
      o.sample_time = 1e-4;
      o.horizon = 20.0;
      o.keep_rows = false;
      const auto t0 = Clock::now();
      const SimResult r = simulate(plant, law, {}, o);
      best = std::max(best, static_cast<double>(r.steps) / seconds_since(t0));
    }
    std::printf("super-twisting + 5th-order differentiator, closed loop: %.3g controller steps/s (target >= 1e5)\n", best);
  }
  for (auto scheme : {DifferentiatorScheme::euler, DifferentiatorScheme::taylor}) {
    double best = 1e300;
    volatile double sink = 0;
    for (int rep = 0; rep < 3; ++rep) {
      HosmDifferentiator d(5, 2.0, scheme);
      d.reset(0.0);
      const int n = 2000000;
      const auto t0 = Clock::now();
      for (int k = 0; k < n; ++k) d.step(std::sin(1e-4 * k), 1e-4);
      best = std::min(best, seconds_since(t0) / n * 1e9);
      sink = sink + d.z(5);
    }
    std::printf("differentiator step n = 5 (%s): %.1f ns (including one sin)\n", differentiator_scheme_name(scheme).c_str(),
                best);
  }
  {
    const auto t0 = Clock::now();
    const SuperTwistingGains g{2.0, 1.5, 1.0};
    const SuperTwistingForm f = super_twisting_form(g);
    const double search = seconds_since(t0);
    CertificateOptions o;
    o.max_boxes = 200000;
    o.threads = 1;
    const auto t1 = Clock::now();
    const Certificate c = certify_loop(super_twisting_problem(g, f.P, super_twisting_rates(f)), o);
    std::printf("super-twisting certificate k1 = 2, k2 = 1.5: form search %.1f ms, verifier %.1f ms (%s)\n", search * 1e3,
                seconds_since(t1) * 1e3, verdict_text(c).c_str());
  }
  return 0;
}
