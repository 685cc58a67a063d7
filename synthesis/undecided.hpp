// The honest third answer of a synthesis problem: neither the positive answer (a verified solution)
// nor the negative one (a proof that none exists) could be established. what() is a one-line reason
// that says what the floating-point computation suggested and what could not be proved.
// Deliberately not a std::invalid_argument: the input is well formed, and callers that treat bad
// input as a user error must not mistake this for it.
#pragma once

#include <stdexcept>

namespace sliver {

class UndecidedAnswer : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sliver
