// `sliver reproduce boundary-layer-cart`: paper 003's two-input cart pendulum under the state-dependent
// boundary layer and the constant layer at three settings (runtime/law_boundary_layer_smc.hpp): reaching
// time, control effort and chattering from the simulations, and the certified ultimate bound of φ
// (runtime/cart_certificates.hpp) on a ladder of levels.
#pragma once

#include "runtime/reproduce_context.hpp"

namespace sliver::runtime {

void reproduce_boundary_layer_cart(ReproduceContext& ctx);

}  // namespace sliver::runtime
