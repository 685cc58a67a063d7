// Paper 001, Theorem 1: the DNN observer's bound needs both Riccati conditions (17) to have positive
// definite solutions. Check: for the designs of `reproduce dnn-furuta` and `dnn-ozonation` (weights
// trained on their open-loop records, every Λ a multiple of I), the verified solver proves both
// conditions (a stabilizing solution enclosed and proved positive definite), after the hypotheses of
// the theorem (Λ's and Q0 positive definite, δ > 0, A Hurwitz) are proved. Exit code 0 when all four
// are proved.
#include <cstdio>

#include "runtime/dnn_experiments.hpp"
#include "synthesis/certainty.hpp"

using namespace sliver;
using namespace sliver::runtime;

int main() {
  int failures = 0;
  for (const char* plant : {"furuta", "ozonation"}) {
    const DnnExperiment e = dnn_experiment(plant, 1.0);
    const DnnDesign d = design_dnn_observer(e.design, e.record);
    for (int j = 0; j < 2; ++j) {
      const bool proved = d.riccati[j].feasible == Certainty::proved;
      std::printf("%s j = %d: %s (%s)\n", plant, j + 1, proved ? "proved" : "not proved", d.riccati[j].reason.c_str());
      if (!proved) ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
