#include "runtime/ismc_region.hpp"

#include <array>
#include <stdexcept>
#include <vector>

#include "numerics/rounding.hpp"

namespace sliver::runtime {

namespace {

// The point law computes x̃ = (x̂ + [Δx_c]) − x_d, u_FF − kᵀx̂ and the reference in double arithmetic
// (libm sin, error below one ulp): for |φ| ≤ 1e5 rad every such value is within 1e-9 of the exact one
// at the same ê and t, so widening each enclosure by 1e-9 makes it contain the point law's intervals.
constexpr double kSlack = 1e-9;

Interval widen(const Interval& v) { return v + Interval(-kSlack, kSlack); }

struct Cell {
  IsmcBox box;
  int depth = 0;
};

using Kind = IsmcBoxKind;

class Classifier {
 public:
  Classifier(const MotorDesign& d, const IsmcParams& p, const IsmcRegionOptions& o)
      : d_(d), p_(p), o_(o), base_(ismc_rig_problem(d, p)) {
    if (p.P(0, 1) != p.P(1, 0)) throw std::invalid_argument("ISMC region: P must be exactly symmetric");
    if (p.S(0) != p.k(0)) throw std::invalid_argument("ISMC region: S_1 must equal k1 (flat feedforward)");
    UpwardRounding up;
    w_lower_ = -((-std::abs(p.P(1, 0)) * p.delta_xc(0)) - std::abs(p.P(1, 1)) * p.delta_xc(1));
  }

  Kind classify(const Cell& c) const {
    UpwardRounding up;
    const Interval& t = c.box[2];
    // Reference over the time box: ω_d = Ω sin²(w t), dω_d/dt = Ω w sin(2 w t) (the law's numbers).
    const Interval w(d_.cycle.frequency()), peak(d_.cycle.peak_rate);
    const Interval s = sin(w * t);
    const Interval rate = widen(peak * sqr(s));
    const Interval accel = widen(peak * w * sin(Interval(2.0) * w * t));
    // sign ω_d: ω_d > 0 inside the cycle, 0 at its ends; the point law's double ω_d (at t, or t plus
    // whole cycles) may round to 0 near the ends, so [0, 1] within 1 ms of them (there ω_d < 1e-5 rad/s).
    const double end_margin = 1e-3;
    const Interval sign_wd = t.lower() >= end_margin && t.upper() <= d_.cycle.period - end_margin
                                 ? Interval(1.0)
                                 : Interval(0.0, 1.0);

    IsmcInputs in;
    in.x_tilde.resize(2);
    in.x.resize(2);
    in.xd_dot.resize(2);
    std::array<bool, 2> straddle{};
    for (int j = 0; j < 2; ++j) {
      in.x_tilde(j) = widen(c.box[static_cast<std::size_t>(j)] + Interval(-p_.delta_xc(j), p_.delta_xc(j)));
      const Interval& e = c.box[static_cast<std::size_t>(j)];
      // Every point's [x̃_j] = ê_j + [−δ_j, δ_j] (enlarged by rounding) contains 0 strictly.
      straddle[static_cast<std::size_t>(j)] = e.upper() < p_.delta_xc(j) && -e.lower() < p_.delta_xc(j);
      // Otherwise the sign pattern must be the same at every point of the box.
      if (!straddle[static_cast<std::size_t>(j)] && definite_sign(in.x_tilde(j)) == 0) return Kind::split;
    }
    if (straddle[0] && straddle[1]) return Kind::near_zero;
    // x1 enters the drift only through 𝔸's zero column (0·[x1] = 0 for any finite [x1]).
    in.x(0) = in.x_tilde(0);
    in.x(1) = widen(in.x_tilde(1) + rate);
    in.xd_dot(0) = rate;
    in.xd_dot(1) = accel;
    // u_FF − kᵀx̂ in error coordinates (S_1 = k1: the φ_d terms cancel exactly).
    const Interval linear =
        widen(-(Interval(p_.k(0)) * c.box[0]) - Interval(p_.k(1)) * c.box[1] +
              (Interval(p_.S(1)) - Interval(p_.k(1))) * rate + Interval(p_.S(2)) * accel);
    const Interval friction(d_.friction_lo, d_.friction_hi);
    in.input = linear + Interval(d_.friction_compensation) * sign_wd - friction * sign(in.x(1));
    const Interval compensation = Interval(d_.friction_compensation) * sign_wd;

    auto torque_kind = [&](const Interval& u, Kind ok) {
      const Interval torque = u + compensation;
      const double slack = kSlack + 1e-12 * mag(torque);
      if (torque.upper() + slack <= o_.torque_limit && -(torque.lower() - slack) <= o_.torque_limit) return ok;
      if (torque.lower() - slack > o_.torque_limit || torque.upper() + slack < -o_.torque_limit)
        return Kind::saturated;
      return Kind::split;
    };
    // The law's own evaluation over the box: [M] and an upper (lower) bound of every point's η_i.
    const IsmcAmplitudes a = ismc_amplitudes(base_, in);
    if (a.active()) {
      // The other bound of η_i. The law computes [M]⁺_i = [M_i] / Σ[M_k]² and [c] in interval arithmetic,
      // each occurrence of β, of x̃ (through (P[x̃])_2 ∈ (P ê)_2 ± w) and of α, T_S independently: so
      // the product of any choice of one value per occurrence lies in the point law's [M]⁺_i [c], and
      // sup([M]⁺_i [c]) is at least the largest such product. Choices: β in [M_i], β in Σ[M_k]², the
      // offset of (P x̃)_2 in each (± w), and α, β, T_S in [c] at the ends of their ranges, the true state
      // x = x̂ in [c]; each choice's value is enclosed over the box and the best bound kept.
      int n_s = 0;
      for (int j = 0; j < 2; ++j) n_s += a.sign_s(j) != 0 ? 1 : 0;
      const Interval e1 = widen(c.box[0]), e2 = widen(c.box[1]);
      const Interval g = Interval(p_.P(1, 0)) * e1 + Interval(p_.P(1, 1)) * e2;
      const Interval g1 = Interval(p_.P(0, 0)) * e1 + Interval(p_.P(0, 1)) * e2;
      const Interval wid = Interval(std::abs(p_.P(1, 0))) * p_.delta_xc(0) + Interval(std::abs(p_.P(1, 1))) * p_.delta_xc(1);
      const Interval omega = e2 + rate;
      const Interval rates = Interval(p_.q(0)) * abs(e1) + Interval(p_.q(1)) * abs(e2);
      std::vector<Interval> pinv, cs;
      for (double ba : {d_.beta_lo, d_.beta_hi})
        for (double bb : {d_.beta_lo, d_.beta_hi})
          for (double sa : {-1.0, 1.0})
            for (double sb : {-1.0, 1.0}) {
              const Interval ga = g + Interval(sa) * wid, gb = g + Interval(sb) * wid;
              if (zero_in(ga) || zero_in(gb)) continue;
              pinv.push_back(Interval(ba) * ga / (Interval(static_cast<double>(n_s)) * sqr(Interval(bb) * gb)));
            }
      for (double al : {d_.alpha_lo, d_.alpha_hi})
        for (double be : {d_.beta_lo, d_.beta_hi})
          for (double ts : {d_.friction_lo, d_.friction_hi}) {
            const Interval f2 = Interval(al) * omega +
                                Interval(be) * (linear + Interval(d_.friction_compensation) * sign_wd -
                                                Interval(ts) * sign(omega)) -
                                accel;
            cs.push_back(-(g1 * e2 + g * f2) - rates - base_.ito_trace);
          }
      std::array<double, 2> best_lo{-kInf, -kInf}, best_hi{kInf, kInf};
      for (int j = 0; j < 2; ++j)
        for (const Interval& pi : pinv)
          for (const Interval& cc : cs) {
            const Interval prod = Interval(a.sign_s(j)) * pi * cc;
            best_lo[static_cast<std::size_t>(j)] = std::max(best_lo[static_cast<std::size_t>(j)], prod.lower());
            best_hi[static_cast<std::size_t>(j)] = std::min(best_hi[static_cast<std::size_t>(j)], prod.upper());
          }
      Interval u = linear;
      for (int j = 0; j < 2; ++j) {
        const auto js = static_cast<std::size_t>(j);
        Interval eta(0.0);
        if (a.cases[js] == IsmcCase::negative) {  // η_i = sup([M]⁺_i [c]) + ε
          const double lo = -((-best_lo[js]) - p_.epsilon), hi = a.eta_range(j).upper();
          eta = Interval(std::min(lo, hi), hi);
        } else if (a.cases[js] == IsmcCase::positive) {  // η_i = inf([M]⁺_i [c]) − ε
          const double lo = a.eta_range(j).lower(), hi = best_hi[js] - p_.epsilon;
          eta = Interval(lo, std::max(lo, hi));
        }
        u += eta * a.sign_s(j);
      }
      return torque_kind(u, Kind::switching);
    }
    // No definite [M_j] over the box: it is the strip only if every point's (P[x̃])_2 contains 0,
    // i.e. |p21 ê1 + p22 ê2| < w, with w = |p21| δ1 + |p22| δ2 (rounded down).
    const Interval g = Interval(p_.P(1, 0)) * c.box[0] + Interval(p_.P(1, 1)) * c.box[1];
    if (mag(g) < w_lower_) return torque_kind(linear, Kind::strip);
    return Kind::split;
  }

 private:
  const MotorDesign& d_;
  const IsmcParams& p_;
  const IsmcRegionOptions& o_;
  IsmcProblem base_;
  double w_lower_ = 0;
};

}  // namespace

IsmcBoxKind classify_ismc_box(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options,
                              const IsmcBox& box) {
  return Classifier(design, params, options).classify({box, 0});
}

IsmcRegion pave_ismc_region(const MotorDesign& d, const IsmcParams& p, const IsmcRegionOptions& o) {
  const Classifier classify(d, p, o);
  std::array<double, 3> full{2 * o.error_half_width(0), 2 * o.error_half_width(1), d.cycle.period};
  IsmcRegion r;
  std::vector<Cell> stack{{{Interval(-o.error_half_width(0), o.error_half_width(0)),
                            Interval(-o.error_half_width(1), o.error_half_width(1)), Interval(0.0, d.cycle.period)},
                           0}};
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    double volume = 1;
    for (std::size_t i = 0; i < 3; ++i) volume *= width(c.box[i]) / full[i];
    if (r.boxes >= o.max_boxes) {
      r.undecided += volume;
      continue;
    }
    ++r.boxes;
    const Kind k = classify.classify(c);
    switch (k) {
      case Kind::switching: r.switching += volume; continue;
      case Kind::strip: r.strip += volume; continue;
      case Kind::near_zero: r.near_zero += volume; continue;
      case Kind::saturated: r.saturated += volume; continue;
      case Kind::split: break;
    }
    if (c.depth >= o.max_depth) {
      r.undecided += volume;
      continue;
    }
    // Split the relatively widest side; time needs less resolution than the error (weight 1/4).
    std::size_t best = 0;
    double best_w = -1;
    for (std::size_t i = 0; i < 3; ++i) {
      const double rel = width(c.box[i]) / full[i] * (i == 2 ? 0.25 : 1.0);
      if (rel > best_w) best_w = rel, best = i;
    }
    const double mid = 0.5 * (c.box[best].lower() + c.box[best].upper());
    Cell lo = c, hi = c;
    lo.box[best] = Interval(c.box[best].lower(), mid);
    hi.box[best] = Interval(mid, c.box[best].upper());
    lo.depth = hi.depth = c.depth + 1;
    stack.push_back(lo);
    stack.push_back(hi);
  }
  return r;
}

}  // namespace sliver::runtime
