// Certified gain tuning: gains k in a box minimising an objective, each returned gain vector sent
// through the verifier (verify/branch_and_bound.hpp) and labelled certified only when the Itô
// condition F(x, p; k) < 0 is proved over the whole region and parameter box.
//
// The gains are parameters of the ItoProblem (their written ranges are ignored; the search box is
// given here). The search sees the condition at sample points of the region (random points, the
// corners of the state x parameter box, the corners of the exclude box): constraints
//     F(s_j; k) / w_j + margin <= 0,   w_j = max(|x_j ./ h|^2, 1e-6) (h the state box half-widths),
// so a candidate is a floating-point guess until the verifier proves it. A refuted candidate's
// witness becomes a new sample point (a counterexample-guided loop), with a local maximum of F / w
// near it (the exchange step), and the margin grows. If no candidate is proved, points between the
// last one and the deepest point of the global search (least max_j F_j / w_j) are tried. Finally
// the segment from the best proved candidate toward the best unproved one of lower objective is
// bisected (each midpoint verified).
//
// Objectives (all minimised):
//   amplitude      sup |a(x, p; k)| over the state box x parameter box, a an expression (the largest
//                  switching or input amplitude the gains need); the search uses the samples, the
//                  reported value is a rigorous upper bound (interval branch and bound), +inf
//                  where a is not defined on the whole box;
//   black_box      a function of k (a simulation cost; +inf when it fails), reported as computed;
//   certified_box  minus a lower bound of the certified volume fraction of a paving of some
//                  parameters (verify/paver.hpp); the search needs no sample constraints.
// A constraint h(x, p; k) <= 0 that involves the gains moves the region with k: a sample outside
// it at k counts as satisfied. A proof over a region that the gains make empty is "vacuous" and
// never labelled certified.
// Deterministic for a given seed, independent of the thread count.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "synthesis/box_search.hpp"
#include "verify/branch_and_bound.hpp"

namespace sliver::synthesis {

struct GainRange {
  std::string name;  // a parameter of the problem
  double lower = 0, upper = 0;
};

enum class TuningObjectiveKind { amplitude, black_box, certified_box };

struct TuningObjective {
  TuningObjectiveKind kind = TuningObjectiveKind::amplitude;
  std::string amplitude;                                      // amplitude: expression text
  std::function<double(const Eigen::VectorXd& gains)> black_box;  // black_box
  std::string description;                                    // for reports ("simulation rms_tracking_error")
  std::vector<std::string> paved;                             // certified_box: parameter names
  double pave_tolerance = 0;                                  // 0: 1/20 of the widest paved range
};

struct TuningOptions {
  BoxSearchOptions search;               // global method, local method, budgets, seed
  std::size_t samples = 200;             // random sample points (corners come on top)
  int rounds = 8;                        // counterexample rounds after the global search
  double margin = 0;                     // initial margin of the sample constraints
  std::size_t verify_boxes = 200'000;    // box budget of each verification
  std::size_t verify_memory = verify::default_memory_budget();  // memory budget of each verification (bytes)
  double min_width = 0;                  // verifier's minimum width; 0: the problem's
  int threads = 0;                       // verifier and paver threads (0: all cores); answers do not depend on it
  int tighten_steps = 6;                 // bisection steps between the best proved and a better unproved candidate
  std::function<void(const std::string&)> progress;  // one line per step when set
};

struct TunedCandidate {
  Eigen::VectorXd gains;
  std::string origin;               // "global", "local round 2", "backoff 0.5", ...
  double search_objective = 0;      // what the search saw (sampled / simulated)
  double objective = 0;             // reported: rigorous bound (amplitude), -fraction (certified_box)
  double sample_violation = 0;      // max(0, max_j F_j / w_j) at the samples, margin excluded
  verify::CertificateStatus status = verify::CertificateStatus::unknown;
  std::optional<verify::Witness> witness;
  verify::BoxCounts boxes;
  bool vacuous = false;  // proved, but every box lay outside the region: these gains empty it
  bool lyapunov = false;  // V proved positive definite as well (verify/positive_definite.hpp)
  // The label: proved, over a region that is not empty, with V positive definite.
  bool certified() const { return status == verify::CertificateStatus::proved && !vacuous && lyapunov; }
};

struct TuningResult {
  std::vector<TunedCandidate> candidates;  // every verified candidate, in the order tried
  std::optional<std::size_t> best_certified;    // least objective among the certified
  std::optional<std::size_t> best_uncertified;  // least objective among the others
  LocalMethod local = LocalMethod::none;        // the local method used (automatic resolved)
  int evaluations = 0;                          // objective evaluations of the searches
  int rounds = 0;                               // counterexample rounds run
  std::size_t samples = 0;                      // sample points at the end (witnesses included)
  double final_margin = 0;
  double seconds = 0;
  bool any_proved() const {
    for (const auto& c : candidates)
      if (c.certified()) return true;
    return false;
  }
};

// Throws std::invalid_argument (one line) for a gain that is not a parameter, an empty or inverted
// gain range, an objective without its data, or a paved name that is not a non-gain parameter.
TuningResult tune_certified_gains(const verify::ItoProblem& problem, const std::vector<GainRange>& gains,
                                  const TuningObjective& objective, const TuningOptions& options);

}  // namespace sliver::synthesis
