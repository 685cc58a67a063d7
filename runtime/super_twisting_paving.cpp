#include "runtime/super_twisting_paving.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/decimal.hpp"
#include "runtime/certificate.hpp"
#include "runtime/super_twisting_boundary.hpp"
#include "runtime/super_twisting_certificate.hpp"

namespace sliver::runtime {

namespace {

struct Paver {
  const QuarticPavingOptions& o;
  QuarticPaving out;
  std::vector<std::pair<double, double>> boundary;  // (k2, k1*(k2)) on a grid, for skipping only
  double step = 0;                                   // its spacing in k2

  // True when the whole box lies left of the boundary (with a gap): stable gains are never skipped
  // unless the float boundary is off by more than the gap.
  bool left_of_boundary(double k1_hi, double k2_lo, double k2_hi) const {
    double least = 1e300;
    for (const auto& [k2, k1] : boundary)
      if (k2 >= k2_lo - step && k2 <= k2_hi + step) least = std::min(least, k1);
    return k1_hi < least - 0.02;
  }

  // With record_certificates, `kept` receives the box's two replayable certificates.
  bool certify(double a, double b, double c, double d, QuarticBoxCertificates& kept) {
    const SuperTwistingQuartic f = super_twisting_quartic_box(o.L, a, b, c, d, 100);
    if (!(f.sampled_margin > 0) || !(f.sampled_min > 0)) return false;
    CertificateOptions co;
    co.max_boxes = o.max_boxes;
    co.threads = 1;
    ++out.verifier_calls;
    LoopProblem dec;
    dec.problem = super_twisting_quartic_gain_problem(f, o.L, a, b, c, d);
    co.replay = o.record_certificates ? &kept.decrease : nullptr;
    const Certificate decrease = certify_loop(dec, co);
    out.seconds += decrease.result.seconds;
    if (decrease.result.status != verify::CertificateStatus::proved) return false;
    ++out.verifier_calls;
    co.replay = o.record_certificates ? &kept.positivity : nullptr;
    const Certificate positive = certify_loop(super_twisting_quartic_positivity(f, super_twisting_quartic_positivity_rate(f)), co);
    out.seconds += positive.result.seconds;
    return positive.result.status == verify::CertificateStatus::proved;
  }

  void pave(double a, double b, double c, double d) {
    if (d <= o.L || left_of_boundary(b, c, d)) {
      out.boxes.push_back({a, b, c, d, QuarticBoxClass::skipped_unstable});
      return;
    }
    QuarticBoxCertificates kept;
    if (certify(a, b, c, d, kept)) {
      if (o.record_certificates) {
        kept.box = out.boxes.size();
        out.certificates.push_back(std::move(kept));
      }
      out.boxes.push_back({a, b, c, d, QuarticBoxClass::certified});
      return;
    }
    if (b - a < 2 * o.min_side - 1e-12 && d - c < 2 * o.min_side - 1e-12) {
      out.boxes.push_back({a, b, c, d, QuarticBoxClass::not_certified});
      return;
    }
    const double m1 = 0.5 * (a + b), m2 = 0.5 * (c + d);
    pave(a, m1, c, m2);
    pave(m1, b, c, m2);
    pave(a, m1, m2, d);
    pave(m1, b, m2, d);
  }
};

}  // namespace

QuarticPaving super_twisting_quartic_paving(const QuarticPavingOptions& o) {
  // About 0.05 apart in k2 (each point is a bisection of the float boundary).
  const int n = std::max(2, static_cast<int>(std::ceil((o.k2_hi - o.k2_lo) / 0.05)));
  Paver p{o, {}, {}, (o.k2_hi - o.k2_lo) / n};
  for (int i = 0; i <= n; ++i) {
    const double k2 = o.k2_lo + p.step * i;
    if (k2 > o.L) p.boundary.emplace_back(k2, super_twisting_k1_boundary(k2, o.L));
  }
  const double w1 = (o.k1_hi - o.k1_lo) / o.initial, w2 = (o.k2_hi - o.k2_lo) / o.initial;
  for (int i = 0; i < o.initial; ++i)
    for (int j = 0; j < o.initial; ++j)
      p.pave(o.k1_lo + i * w1, o.k1_lo + (i + 1) * w1, o.k2_lo + j * w2, o.k2_lo + (j + 1) * w2);
  const double total = (o.k1_hi - o.k1_lo) * (o.k2_hi - o.k2_lo);
  for (const auto& b : p.out.boxes) {
    const double area = (b.k1_hi - b.k1_lo) * (b.k2_hi - b.k2_lo) / total;
    if (b.cls == QuarticBoxClass::certified) p.out.fraction_certified += area;
    if (b.cls == QuarticBoxClass::skipped_unstable) p.out.fraction_skipped += area;
  }
  return p.out;
}

verify::CertificateBundle quartic_paving_bundle(const QuarticPaving& paving, const QuarticPavingOptions& o,
                                                const std::string& description) {
  verify::CertificateBundle bundle;
  bundle.description = description;
  bundle.paved = {"k1", "k2"};
  bundle.parameter_box = {{format_double(o.k1_lo), format_double(o.k1_hi)}, {format_double(o.k2_lo), format_double(o.k2_hi)}};
  for (const QuarticBoxCertificates& c : paving.certificates) {
    const QuarticPavedBox& b = paving.boxes[c.box];
    bundle.members.push_back({{{format_double(b.k1_lo), format_double(b.k1_hi)}, {format_double(b.k2_lo), format_double(b.k2_hi)}},
                              c.positivity,
                              c.decrease});
  }
  bundle.seconds = paving.seconds;
  return bundle;
}

}  // namespace sliver::runtime
