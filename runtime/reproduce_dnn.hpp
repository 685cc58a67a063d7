// `sliver reproduce dnn-furuta` and `dnn-ozonation`: the DNN observer with HOSM neurocontrol of
// paper 001 on its two examples (docs/reproduce/README.md has the tables).
#pragma once

#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {

void reproduce_dnn_furuta(ReproduceContext& ctx);
void reproduce_dnn_ozonation(ReproduceContext& ctx);

}  // namespace sliver::runtime
