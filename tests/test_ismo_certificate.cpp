// The ISMO certificate: its branch and bound problem is built from the one model (a plant or design
// number changed once changes the problem), the simulated observer uses the robust H_p and P of the
// proof, the region paving agrees with the point law at sample points (switching boxes: L V < −q|e1| at
// true configurations with the law's h_s; strip boxes: the law's h_s is 0), and a wrong H_p or a q too
// large is not proved.
#include <catch2/catch.hpp>

#include <random>

#include "numerics/rounding.hpp"
#include "runtime/certificate.hpp"
#include "runtime/ismo_certificate.hpp"

using namespace sliver;
using namespace sliver::runtime;

namespace {

struct Setup {
  MotorDesign d;
  plants::MotorRigParams plant;
  IsmoParams p;
  IsmoGains g;
  Setup() {
    p.delta_y = 3.0 * plant.measurement_noise;
    g = ismo_robust_gains(d, p.Q, p.gain_weight);
  }
};

IsmoCertificateOptions small_budget() {
  IsmoCertificateOptions o;
  o.max_boxes = 5000;
  return o;
}

std::string constant(const verify::ItoProblem& pr, const std::string& name) {
  const auto it = pr.constants.find(name);
  return it == pr.constants.end() ? "" : it->second;
}

}  // namespace

TEST_CASE("ISMO certificate: the problem follows the model and the gains", "[ismo]") {
  Setup s;
  const auto o = small_budget();
  const auto base = ismo_problem(s.d, s.plant, s.p, s.g, 1e-3, o).problem;
  REQUIRE(base.states.size() == 2);
  CHECK(constant(base, "Hp2") == plants::exact_text(s.g.Hp(1)));

  plants::MotorRigParams noisier = s.plant;
  noisier.torque_limit = 2.5;
  const auto limited = ismo_problem(s.d, noisier, s.p, s.g, 1e-3, o).problem;
  CHECK(constant(limited, "u_max") != constant(base, "u_max"));

  IsmoParams p2 = s.p;
  p2.process_noise = 0.1;
  const auto noisy = ismo_problem(s.d, s.plant, p2, s.g, 1e-3, o).problem;
  CHECK((noisy.diffusion != base.diffusion || noisy.constants != base.constants));

  MotorDesign d2 = s.d;
  d2.beta_hi = 100.0;
  const auto wider = ismo_problem(d2, s.plant, s.p, s.g, 1e-3, o).problem;
  bool changed = false;
  for (std::size_t i = 0; i < wider.params.size(); ++i)
    if (wider.params[i].name == "beta") changed = wider.params[i].outer.upper() != base.params[i].outer.upper();
  CHECK(changed);

  // The observer that runs uses the proved robust gains.
  const IsmoMonitor monitor(s.d, s.p);
  CHECK(monitor.Hp() == s.g.Hp);
  CHECK(monitor.P() == s.g.P);
  CHECK(s.g.margin > 0);
}

TEST_CASE("ISMO region: classified boxes agree with the point law at sample points", "[ismo]") {
  Setup s;
  const double ts = 1e-3;
  const IsmoRule rule(s.d, s.p, s.g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const IsmoBox whole = ismo_region_box(s.d, s.plant, IsmoCertificateOptions{});
  auto at = [&](const Interval& v, double f) { return v.lower() + f * (v.upper() - v.lower()); };
  const double trace = [&] {
    const Eigen::Matrix2d G = rule.diffusion(ts);
    return 0.5 * (G.transpose() * s.g.P * G).trace();
  }();
  int switching = 0, strip = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::array<double, 5> c{}, h{};
    for (std::size_t i = 0; i < 5; ++i) {
      c[i] = at(whole[i], u01(rng));
      h[i] = 0.01 * u01(rng) * (whole[i].upper() - whole[i].lower());
    }
    if (trial % 4 == 0) c[0] = (u01(rng) - 0.5) * 2e-3, h[0] = 1e-4;  // near the strip
    IsmoBox box;
    for (std::size_t i = 0; i < 5; ++i) box[i] = Interval(c[i] - h[i], c[i] + h[i]);
    const IsmoBoxKind kind = classify_ismo_box(rule, s.p, ts, box);
    if (kind != IsmoBoxKind::switching && kind != IsmoBoxKind::strip) continue;
    (kind == IsmoBoxKind::switching ? switching : strip) += 1;
    for (int k = 0; k < 6; ++k) {
      std::array<double, 5> v{};
      for (std::size_t i = 0; i < 5; ++i) v[i] = c[i] + h[i] * (2 * u01(rng) - 1);
      const double sd = k % 2;
      IsmoRuleOutput out;
      {
        UpwardRounding up;
        out = rule({Interval(v[0]), Interval(v[1]), Interval(v[2]), Interval(v[3]), Interval(v[4]), Interval(sd)}, ts);
      }
      const double hs = std::clamp(out.h, 0.0, rule.clip(v[0], ts));
      if (kind == IsmoBoxKind::strip) {
        CHECK(hs == 0.0);
        continue;
      }
      const double e1 = v[0] + s.p.delta_y * (2 * u01(rng) - 1), e2 = s.p.delta_e2 * (2 * u01(rng) - 1);
      const double al = at(Interval(s.d.alpha_lo, s.d.alpha_hi), u01(rng));
      const double be = at(Interval(s.d.beta_lo, s.d.beta_hi), u01(rng));
      const double fr = at(Interval(s.d.friction_lo, s.d.friction_hi), u01(rng));
      const double x2 = v[1] + e2;
      Eigen::Vector2d edot(e2, al * x2 - v[2] * v[1] + (be - v[3]) * v[4] +
                                   be * (s.d.friction_compensation * sd - fr * plants::sign(x2)));
      edot -= s.g.Hp * e1 + rule.kappa() * (hs * out.sign);
      const Eigen::Vector2d e(e1, e2);
      const double lv = e.dot(s.g.P * edot) + trace;
      CHECK(lv < -s.p.q * std::abs(e1) + 1e-9);
    }
  }
  CHECK(switching > 20);
  CHECK(strip > 20);
}

TEST_CASE("ISMO certificate: a wrong H_p or a q too large is not proved", "[ismo]") {
  Setup s;
  const auto o = small_budget();
  const IsmoRegion good = pave_ismo_region(s.d, s.plant, s.p, s.g, 1e-3, o);
  CHECK(good.switching > 0);
  CHECK(std::abs(good.switching + good.strip + good.clipped + good.undecided - 1.0) < 1e-9);

  IsmoGains wrong = s.g;
  wrong.Hp = Eigen::Vector2d(-40.0, 0.0);  // A − H_p C not Hurwitz
  CertificateOptions co;
  co.max_boxes = 2000;
  co.threads = 1;
  const Certificate cw = certify_loop(ismo_problem(s.d, s.plant, s.p, wrong, 1e-3, o), co);
  CHECK_FALSE(cw.certified());
  CHECK(cw.result.status != verify::CertificateStatus::proved);

  IsmoParams greedy = s.p;
  greedy.q = 1e4;
  const IsmoRegion r = pave_ismo_region(s.d, s.plant, greedy, s.g, 1e-3, o);
  CHECK(r.switching < good.switching);
  const Certificate cq = certify_loop(ismo_problem(s.d, s.plant, greedy, s.g, 1e-3, o), co);
  CHECK_FALSE(cq.certified());
}

TEST_CASE("ISMO certificate: the strip's witness is a true counterexample of the error dynamics", "[ismo]") {
  Setup s;
  const double ts = 1e-3;
  CertificateOptions co;
  co.max_boxes = 2000;
  co.threads = 1;
  LoopProblem loop = ismo_problem(s.d, s.plant, s.p, s.g, ts, small_budget());
  loop.ismo_region = nullptr;
  const Certificate c = certify_loop(loop, co);
  REQUIRE(c.result.status == verify::CertificateStatus::refuted);
  REQUIRE(c.result.witness);
  // Variables: e1, e2, alpha, beta, alpha_hat, beta_hat, omega_hat, u, T_S, z (sign ω_d = max(sign z, 0)).
  const auto& w = c.result.witness->point;
  REQUIRE(w.size() == 10);
  const double e1 = w[0], e2 = w[1], al = w[2], be = w[3], ah = w[4], bh = w[5], wh = w[6], u = w[7], fr = w[8],
               sd = std::max(plants::sign(w[9]), 0.0);
  CHECK(std::abs(e1) <= 2.0 * s.p.delta_y * (1 + 1e-9));
  CHECK(std::abs(u + s.d.friction_compensation * sd) <= s.plant.torque_limit);
  // The error dynamics written out by hand (h_s = 0), independently of the model code.
  const double x2 = wh + e2;
  Eigen::Vector2d edot(e2, al * x2 - ah * wh + (be - bh) * u + be * (s.d.friction_compensation * sd - fr * plants::sign(x2)));
  edot -= s.g.Hp * e1;
  const IsmoRule rule(s.d, s.p, s.g);
  const Eigen::Matrix2d G = rule.diffusion(ts);
  const Eigen::Vector2d e(e1, e2);
  const double lv = e.dot(s.g.P * edot) + 0.5 * (G.transpose() * s.g.P * G).trace();
  CHECK(lv >= -s.p.q * std::abs(e1));
}
