// replay_certificate: the independent checker behind `sliver check`.
//
// From the certificate alone it rebuilds the problem (parsing the expressions with the expression
// parser, building F = dV/dt + grad V . f + 1/2 tr(g^T Hess V g) + q^T|x| itself), re-derives every
// leaf box from the recorded tree and confirms, with its own MPFI interval evaluation
// (check/mpfi_evaluator), that: the recorded enclosures contain the written inputs, the tree's root is
// the problem's box, the tree is complete (so its leaves cover the box), and every leaf's claim holds.
// Its enclosures of F are the natural extensions of the expression tree and of its own regrouped
// polynomial form (check/polynomial_form), intersected, then the mean-value form in the variables with
// a derivative enclosure and the monotone faces; a leaf they do not confirm at once is bisected by the
// checker, up to max_boxes_per_leaf boxes. Format: docs/verify.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "numerics/json_input.hpp"

namespace sliver::check {

// Malformed certificate (missing field, wrong type, unknown version): exit 2 in `sliver check`.
class MalformedCertificate : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ReplayOptions {
  std::size_t max_boxes_per_leaf = 4096;  // checker boxes (its own bisection) per recorded leaf
  unsigned long precision = 128;          // MPFI bits of the inputs' enclosures and the witnesses
  unsigned long box_precision = 64;       // MPFI bits of the leaf boxes' enclosures (outward, so any
                                          // precision is sound; 64 bits keep MPFR on one limb)
};

struct ReplayReport {
  bool confirmed = false;
  std::string failure;          // the first failing item (a leaf, an input, the tree), when not confirmed
  std::string command;          // "verify" or "pave"
  std::string status;           // verify: the status confirmed; pave: "N certified, ..." counts
  std::size_t leaves = 0;
  std::size_t counts[6] = {0, 0, 0, 0, 0, 0};  // per leaf verdict
  std::size_t checker_boxes = 0;  // boxes the checker evaluated
  std::size_t split_leaves = 0;   // leaves it bisected further
  double seconds = 0;
  double proof_seconds = 0;       // as recorded
  std::size_t file_bytes = 0;
};

// Throws MalformedCertificate for input that is not a certificate of this format.
ReplayReport replay_certificate(const Json& certificate, const ReplayOptions& options = {});

// The bytes of a "zlib+base64" field (`where`.data holding `expected` bytes when inflated); throws
// MalformedCertificate naming `where` when the text is not that.
std::vector<std::uint8_t> decode_packed(const std::string& text, std::size_t expected, const std::string& where);

}  // namespace sliver::check
