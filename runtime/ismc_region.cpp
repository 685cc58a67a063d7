#include "runtime/ismc_region.hpp"

#include <algorithm>
#include <array>
#include <cmath>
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

double down2(double v) { return std::nextafter(std::nextafter(v, -kInf), -kInf); }
double up2(double v) { return std::nextafter(std::nextafter(v, kInf), kInf); }

// An interval-valued function over a box: its lower endpoint lies in lo, its upper endpoint in hi at
// every point of the box. Each operation encloses the endpoints of the exact result of the point
// law's operands and then widens lo downwards and hi upwards by 2^-49 of the operands' magnitude: the
// point law rounds each endpoint outwards by at most one ulp of its intermediate results, whatever
// order it sums in (a sum of a few terms, each at most that magnitude).
struct Ends {
  Interval lo, hi;
};

double mag(const Ends& a) { return std::max(sliver::mag(a.lo), sliver::mag(a.hi)); }
Ends point(const Interval& v) { return {v, v}; }
Ends rounded(const Interval& lo, const Interval& hi, double scale) {
  const double e = scale * 0x1p-49 + 1e-300;  // upward rounding: e ≥ the exact product
  return {Interval(-((-lo.lower()) + e), lo.upper()), Interval(hi.lower(), hi.upper() + e)};
}
Ends operator+(const Ends& a, const Ends& b) { return rounded(a.lo + b.lo, a.hi + b.hi, mag(a) + mag(b)); }
Ends operator-(const Ends& a, const Ends& b) { return rounded(a.lo - b.hi, a.hi - b.lo, mag(a) + mag(b)); }
Ends operator-(const Ends& a) { return {-a.hi, -a.lo}; }  // exact
Ends min_max(const std::array<Interval, 4>& v) {
  double lo_l = kInf, lo_u = kInf, hi_l = -kInf, hi_u = -kInf, scale = 0;
  for (const Interval& p : v) {
    lo_l = std::min(lo_l, p.lower());
    lo_u = std::min(lo_u, p.upper());
    hi_l = std::max(hi_l, p.lower());
    hi_u = std::max(hi_u, p.upper());
    scale = std::max(scale, sliver::mag(p));
  }
  return rounded(Interval(lo_l, lo_u), Interval(hi_l, hi_u), scale);
}
// The endpoints of a product are the smallest and largest of the four endpoint products.
Ends operator*(const Ends& a, const Ends& b) {
  return min_max({a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi});
}
// Only for divisors positive at every point of the box (b.lo.lower() > 0).
Ends operator/(const Ends& a, const Ends& b) {
  return min_max({a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi});
}
// Multiplication by an exact sign s ∈ {−1, 0, 1} (exact in the law).
Ends scaled(const Ends& a, int s) { return s > 0 ? a : s < 0 ? -a : point(Interval(0.0)); }
// sqr of an interval: [l², u²] when l ≥ 0, [u², l²] when u ≤ 0, else [0, max(l², u²)].
Ends sqr_ends(const Ends& a) {
  const double scale = std::max(sqr(a.lo).upper(), sqr(a.hi).upper());
  if (a.lo.lower() >= 0) return rounded(sqr(a.lo), sqr(a.hi), scale);
  if (a.hi.upper() <= 0) return rounded(sqr(a.hi), sqr(a.lo), scale);
  const double m = up2(scale);
  return {Interval(0.0, m), Interval(0.0, m)};
}
// abs of an interval with the sign pattern s (1: positive, −1: negative, 0: contains 0) at every point.
Ends abs_ends(const Ends& a, int s) {
  if (s > 0) return a;
  if (s < 0) return -a;
  return {Interval(0.0), Interval(std::max(-a.lo.upper(), a.hi.lower()), std::max(-a.lo.lower(), a.hi.upper()))};
}
// sign of an interval: [sign(l), sign(u)].
Ends sign_ends(const Ends& a) { return {sign(a.lo), sign(a.hi)}; }

// The sign pattern of an interval at every point of the box: 1, −1, 0 (contains 0 everywhere) or 2 (mixed).
int pattern(const Ends& a) {
  if (a.lo.lower() > 0) return 1;
  if (a.hi.upper() < 0) return -1;
  if (a.lo.upper() <= 0 && a.hi.lower() >= 0) return 0;
  return 2;
}

struct Cell {
  IsmcBox box;
  int depth = 0;
};

using Kind = IsmcBoxKind;

class Classifier {
 public:
  Classifier(const MotorDesign& d, const IsmcParams& p, const IsmcRegionOptions& o) : d_(d), p_(p), o_(o) {
    if (p.P(0, 1) != p.P(1, 0)) throw std::invalid_argument("ISMC region: P must be exactly symmetric");
    if (p.S(0) != p.k(0)) throw std::invalid_argument("ISMC region: S_1 must equal k1 (flat feedforward)");
    UpwardRounding up;
    ito_ = ismc_rig_problem(d, p).ito_trace;
  }

  // The law's operations (law_ismc.cpp, ismc_inputs and ismc_amplitudes) on endpoint enclosures.
  // with_chosen: also the bounds of chosen_products (tighter on large boxes, costlier).
  IsmcBoxBounds bounds(const IsmcBox& box, bool with_chosen) const {
    UpwardRounding up;
    IsmcBoxBounds out;
    const Interval& t = box[2];
    // Reference over the time box: ω_d = Ω sin²(w t), dω_d/dt = Ω w sin(2 w t) (the law's numbers).
    const Interval w(d_.cycle.frequency()), peak(d_.cycle.peak_rate);
    const Interval rate = widen(peak * sqr(sin(w * t)));
    const Interval accel = widen(peak * w * sin(Interval(2.0) * w * t));
    // sign ω_d: ω_d > 0 inside the cycle, 0 at its ends; the point law's double ω_d (at t, or t plus
    // whole cycles) may round to 0 near the ends, so [0, 1] within 1 ms of them (there ω_d < 1e-5 rad/s).
    const double end_margin = 1e-3;
    const Interval sign_wd = t.lower() >= end_margin && t.upper() <= d_.cycle.period - end_margin
                                 ? Interval(1.0)
                                 : Interval(0.0, 1.0);
    std::array<Ends, 2> xt, x;
    std::array<int, 2> s{};
    for (std::size_t j = 0; j < 2; ++j) {
      const Interval delta(p_.delta_xc(static_cast<Eigen::Index>(j)));
      xt[j] = {widen(box[j] - delta), widen(box[j] + delta)};
      s[j] = pattern(xt[j]);
      if (s[j] == 2) return out;  // the sign pattern of [x̃] changes inside the box
    }
    // x1 enters the drift only through 𝔸's zero column (0·[x1] = 0 for any finite [x1]).
    x[0] = xt[0];
    x[1] = {widen(box[1] + rate - Interval(p_.delta_xc(1))), widen(box[1] + rate + Interval(p_.delta_xc(1)))};
    // u_FF − kᵀx̂ in error coordinates (S_1 = k1: the φ_d terms cancel exactly).
    const Interval linear =
        widen(-(Interval(p_.k(0)) * box[0]) - Interval(p_.k(1)) * box[1] +
              (Interval(p_.S(1)) - Interval(p_.k(1))) * rate + Interval(p_.S(2)) * accel);
    const Interval compensation = Interval(d_.friction_compensation) * sign_wd;
    const Ends friction{Interval(d_.friction_lo), Interval(d_.friction_hi)};
    const Ends input = point(linear) + point(compensation) - friction * sign_ends(x[1]);
    const Ends alpha{Interval(d_.alpha_lo), Interval(d_.alpha_hi)}, beta{Interval(d_.beta_lo), Interval(d_.beta_hi)};
    // Drift 𝔸[x] + 𝔹[input] − ẋ_d: f1 = [x2] − ω_d, f2 = [β][input] − dω_d/dt + [α][x2].
    const Ends f1 = x[1] - point(rate);
    const Ends f2 = beta * input - point(accel) + alpha * x[1];
    std::array<Ends, 2> px;
    for (std::size_t i = 0; i < 2; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      px[i] = point(Interval(0.0)) + point(Interval(p_.P(ii, 0))) * xt[0] + point(Interval(p_.P(ii, 1))) * xt[1];
    }
    const Ends vdot = px[0] * f1 + px[1] * f2;
    const Ends rates =
        point(Interval(p_.q(0))) * abs_ends(xt[0], s[0]) + point(Interval(p_.q(1))) * abs_ends(xt[1], s[1]);
    const Ends c = -vdot - rates - point(ito_);
    // [M_j] = [β] (P |[x̃]|)_{2 j} = [β] Σ_i p_{2i} [x̃_i] s_j (the 𝔹(0) = 0 term adds an exact 0).
    std::array<Ends, 2> m;
    for (std::size_t j = 0; j < 2; ++j) {
      Ends pk = point(Interval(0.0));
      for (std::size_t i = 0; i < 2; ++i) pk = pk + point(Interval(p_.P(1, static_cast<Eigen::Index>(i)))) * scaled(xt[i], s[j]);
      m[j] = point(Interval(0.0)) + beta * pk;
    }
    if (s[0] == 0 && s[1] == 0) {  // [M] = 0: u_S = 0
      out.decided = true;
      out.kind = Kind::near_zero;
      out.torque = linear + compensation;
      return out;
    }
    // Definite at every point, or containing 0 at every point, for every j.
    bool all_definite = true, none_definite = true;
    for (std::size_t j = 0; j < 2; ++j) {
      const bool definite_everywhere = m[j].hi.upper() < 0 || m[j].lo.lower() > 0;
      const bool zero_everywhere = m[j].hi.lower() >= 0 && m[j].lo.upper() <= 0;
      if (!definite_everywhere && !zero_everywhere) return out;
      if (s[j] != 0) (definite_everywhere ? none_definite : all_definite) = false;
    }
    out.decided = true;
    if (none_definite) {
      out.kind = Kind::strip;
      out.torque = linear + compensation;
      return out;
    }
    if (!all_definite) return IsmcBoxBounds{};  // cannot happen on the rig (M_j = ±β (P[x̃])_2)
    out.kind = Kind::switching;
    const Ends norm2 = point(Interval(0.0)) + sqr_ends(m[0]) + sqr_ends(m[1]);
    if (!(norm2.lo.lower() > 0)) return IsmcBoxBounds{};
    const double eps = p_.epsilon;
    const std::array<Chosen, 2> chosen =
        with_chosen ? chosen_products(box, s, linear, compensation, rate, accel) : std::array<Chosen, 2>{};
    Interval u = linear + compensation;
    for (std::size_t j = 0; j < 2; ++j) {
      if (s[j] == 0) continue;  // M_j = 0 exactly: η_j = 0
      const Ends prod = (m[j] / norm2) * c;
      // η_j = sup(prod) + ε rounded up when M_j < 0, inf(prod) − ε rounded down when M_j > 0; the
      // bounds below are rounded outwards (−((−a) − b) is a + b rounded down in upward rounding). The
      // chosen products bound the same endpoint from the other side; the tighter bound is kept.
      if (m[j].hi.upper() < 0) {
        const double lo = std::max(prod.hi.lower(), chosen[j].lower);
        out.eta[j] = Interval(down2(-((-lo) - eps)), up2(prod.hi.upper() + eps));
      } else {
        const double hi = std::min(prod.lo.upper(), chosen[j].upper);
        out.eta[j] = Interval(down2(-((-prod.lo.lower()) + eps)), up2(hi - eps));
      }
      u += out.eta[j] * Interval(static_cast<double>(s[j]));
    }
    out.torque = u;
    return out;
  }

  // A second bound of the endpoint sup([M]⁺_j[c]) (inf when M_j > 0) from the inside: the law computes
  // [M]⁺_j = [M_j] / Σ[M_k]² and [c] in interval arithmetic, each occurrence of β, of x̃ (through
  // (P[x̃])_2 ∈ (P ê)_2 ± w) and of α, T_S independently, so the product of any choice of one value per
  // occurrence lies in the point law's [M]⁺_j [c], and sup([M]⁺_j [c]) is at least the largest such
  // product. Choices: β in [M_j], β in Σ[M_k]², the offset of (P x̃)_2 in each (± w), and α, β, T_S in
  // [c] at the ends of their ranges, the true state x = x̂ in [c]; each choice's value is enclosed over
  // the box. Returns [largest lower bound, smallest upper bound] of the chosen products for each j
  // (lower ≤ sup and upper ≥ inf of the point law's product at every point of the box).
  struct Chosen {
    double lower = -kInf, upper = kInf;
  };
  std::array<Chosen, 2> chosen_products(const IsmcBox& box, const std::array<int, 2>& s, const Interval& linear,
                                          const Interval& compensation, const Interval& rate,
                                          const Interval& accel) const {
    int n_s = 0;
    for (int j : s) n_s += j != 0 ? 1 : 0;
    const Interval e1 = widen(box[0]), e2 = widen(box[1]);
    const Interval g = Interval(p_.P(1, 0)) * e1 + Interval(p_.P(1, 1)) * e2;
    const Interval g1 = Interval(p_.P(0, 0)) * e1 + Interval(p_.P(0, 1)) * e2;
    const Interval wid =
        Interval(std::abs(p_.P(1, 0))) * p_.delta_xc(0) + Interval(std::abs(p_.P(1, 1))) * p_.delta_xc(1);
    const Interval omega = e2 + rate;
    const Interval rates = Interval(p_.q(0)) * abs(e1) + Interval(p_.q(1)) * abs(e2);
    std::array<Interval, 16> pinv;
    std::size_t np = 0;
    for (double ba : {d_.beta_lo, d_.beta_hi})
      for (double bb : {d_.beta_lo, d_.beta_hi})
        for (double sa : {-1.0, 1.0})
          for (double sb : {-1.0, 1.0}) {
            const Interval ga = g + Interval(sa) * wid, gb = g + Interval(sb) * wid;
            if (zero_in(ga) || zero_in(gb)) continue;
            pinv[np++] = Interval(ba) * ga / (Interval(static_cast<double>(n_s)) * sqr(Interval(bb) * gb));
          }
    std::array<Interval, 8> cs;
    std::size_t nc = 0;
    for (double al : {d_.alpha_lo, d_.alpha_hi})
      for (double be : {d_.beta_lo, d_.beta_hi})
        for (double ts : {d_.friction_lo, d_.friction_hi}) {
          const Interval f2 = Interval(al) * omega + Interval(be) * (linear + compensation - Interval(ts) * sign(omega)) -
                              accel;
          cs[nc++] = -(g1 * e2 + g * f2) - rates - ito_;
        }
    std::array<Chosen, 2> out{};
    for (std::size_t j = 0; j < 2; ++j) {
      double lo = -kInf, hi = kInf;
      for (std::size_t a = 0; a < np; ++a)
        for (std::size_t b = 0; b < nc; ++b) {
          const Interval prod = Interval(static_cast<double>(s[j])) * pinv[a] * cs[b];
          lo = std::max(lo, prod.lower());
          hi = std::min(hi, prod.upper());
        }
      out[j] = {lo, hi};  // s_j [β G] / (n_s sqr([β] G)) is [M]⁺_j: the products are elements of [M]⁺_j [c]
    }
    return out;
  }

  Kind classify(const IsmcBox& box) const {
    const Kind k = classify(bounds(box, false));
    return k == Kind::split && box_may_switch_ ? classify(bounds(box, true)) : k;
  }

  Kind classify(const IsmcBoxBounds& b) const {
    box_may_switch_ = b.decided && b.kind == Kind::switching;
    if (!b.decided) return Kind::split;
    // The law's final double sum adds rounding of relative size 1e-15 per term.
    const double slack = kSlack + 1e-12 * sliver::mag(b.torque);
    if (b.torque.upper() + slack <= o_.torque_limit && -(b.torque.lower() - slack) <= o_.torque_limit) return b.kind;
    if (b.torque.lower() - slack > o_.torque_limit || b.torque.upper() + slack < -o_.torque_limit)
      return Kind::saturated;
    return Kind::split;
  }

 private:
  const MotorDesign& d_;
  const IsmcParams& p_;
  const IsmcRegionOptions& o_;
  Interval ito_{0.0};
  mutable bool box_may_switch_ = false;  // the last classified bounds were of a switching box
};

}  // namespace

IsmcBoxKind classify_ismc_box(const MotorDesign& design, const IsmcParams& params, const IsmcRegionOptions& options,
                              const IsmcBox& box) {
  return Classifier(design, params, options).classify(box);
}

IsmcBoxBounds ismc_box_bounds(const MotorDesign& design, const IsmcParams& params, const IsmcBox& box) {
  const IsmcRegionOptions o;
  return Classifier(design, params, o).bounds(box, true);
}

IsmcStripBounds ismc_strip_bounds(const IsmcParams& p) {
  UpwardRounding up;
  IsmcStripBounds b;
  const double a1 = std::abs(p.P(1, 0)), a2 = std::abs(p.P(1, 1));
  // (P[x̃])_2 ∋ 0 at the law's [x̃_j] ⊆ ê_j ± (δ_j + 1e-9) leaves |(P ê)_2| ≤ w + (|p21| + |p22|)·1e-9 plus
  // the law's rounding of the sum (far below another 1e-9 of the same weight); x̃ = ê + o adds w.
  b.layer = 2 * (a1 * p.delta_xc(0) + a2 * p.delta_xc(1)) + (a1 + a2) * (2 * kSlack);
  b.offset = std::abs(p.k(0)) * p.delta_xc(0) + std::abs(p.k(1)) * p.delta_xc(1) + kSlack;
  for (int j = 0; j < 2; ++j) b.near[static_cast<std::size_t>(j)] = 2 * p.delta_xc(j) + 2 * kSlack;
  return b;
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
      r.undetermined += volume;
      continue;
    }
    ++r.boxes;
    switch (classify.classify(c.box)) {
      case Kind::switching: r.switching += volume; continue;
      case Kind::strip: r.strip += volume; continue;
      case Kind::near_zero: r.near_zero += volume; continue;
      case Kind::saturated: r.saturated += volume; continue;
      case Kind::split: break;
    }
    if (c.depth >= o.max_depth) {
      r.undetermined += volume;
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
