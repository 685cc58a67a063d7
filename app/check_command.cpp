// sliver check: replays a certificate written by `sliver verify --certificate` or `sliver pave
// --certificate` (or a matrix-equation certificate of `sliver synth ... --certificate`, or a
// certificate bundle of `sliver reproduce`) with the independent checker (check/): exit 0 when every
// claim is confirmed, 1 when
// one is not (the first failing item is named), 2 for a file that is not a certificate.
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/subcommands.hpp"
#include "check/bundle_replay.hpp"
#include "check/replay.hpp"
#include "check/riccati_replay.hpp"
#include "numerics/decimal.hpp"

namespace sliver::app {

namespace {

struct CheckOptions {
  std::string file;
  std::size_t max_boxes_per_leaf = 4096;
};

int print_rejection(const std::string& failure) {
  std::cerr << "sliver check: rejected: " << failure << "\n";
  std::cout << "certificate: rejected\n";
  return 1;
}

void print_cost(std::size_t bytes, std::size_t leaves, double seconds, double proof_seconds) {
  std::cout << "bytes per leaf: " << format_double(leaves ? static_cast<double>(bytes) / static_cast<double>(leaves) : 0.0)
            << "\n"
            << "replay seconds: " << format_double(seconds) << " (proof: " << format_double(proof_seconds) << ")\n";
}

int report_bundle(const check::BundleReport& r, std::size_t bytes) {
  if (!r.confirmed) return print_rejection(r.failure);
  std::cout << "certificate: confirmed (bundle " << r.kind << ": " << r.members << " members, "
            << r.certificates << " certificates proved)\n"
            << "covered: " << format_double(r.covered_fraction) << " of the paved box\n"
            << "leaves: " << r.leaves << "\n"
            << "checker boxes: " << r.checker_boxes << "\n";
  print_cost(bytes, r.leaves, r.seconds, r.proof_seconds);
  return kExitOk;
}

int run_check(const CheckOptions& o) {
  std::ifstream in(o.file, std::ios::binary);
  if (!in) {
    std::cerr << "sliver check: cannot read '" << o.file << "'\n";
    return kExitBadInput;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  check::ReplayReport r;
  try {
    check::ReplayOptions options;
    options.max_boxes_per_leaf = o.max_boxes_per_leaf;
    const Json document = Json::parse(text);
    // Matrix-equation certificates (synth lyap|care|dnn-riccati) have their own checker.
    if (check::is_matrix_certificate(document)) return check::check_matrix_certificate(o.file, document, std::cout, std::cerr);
    if (check::is_certificate_bundle(document)) return report_bundle(check::replay_bundle(document, options), text.size());
    r = check::replay_certificate(document, options);
  } catch (const std::exception& e) {
    std::cerr << "sliver check: " << o.file << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!r.confirmed) return print_rejection(r.failure);
  std::cout << "certificate: confirmed (" << r.command << ": " << r.status << ")\n"
            << "leaves: " << r.leaves << " (" << r.counts[0] << " proved, " << r.counts[1] + r.counts[5] << " refuted, "
            << r.counts[2] << " excluded, " << r.counts[3] << " constraint, " << r.counts[4] << " undecided)\n"
            << "checker boxes: " << r.checker_boxes << " (" << r.split_leaves << " leaves split further)\n";
  print_cost(text.size(), r.leaves, r.seconds, r.proof_seconds);
  return kExitOk;
}

}  // namespace

void add_check_command(CLI::App& cli, Action& action) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = cli.add_subcommand("check", "Replay a certificate with the independent checker (exit 0 confirmed, 1 rejected)");
  cmd->add_option("file", o->file, "Certificate file written by verify/pave or synth lyap/care/dnn-riccati --certificate")
      ->required();
  cmd->add_option("--max-boxes-per-leaf", o->max_boxes_per_leaf,
                  "Boxes the checker may bisect a leaf into when its enclosures do not confirm it at once")
      ->default_val(4096)
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30));
  cmd->callback([&action, o] { action = [o] { return run_check(*o); }; });
}

}  // namespace sliver::app
