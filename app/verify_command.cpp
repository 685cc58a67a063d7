// sliver verify: certify the Itô/Lyapunov condition of a spec (exit 0 proved, 10 refuted, 20 unknown,
// 30 vacuous, 2 bad input). See docs/verify.md.
#include <iostream>

#include "app/builtin_specs.hpp"
#include "app/option_checks.hpp"
#include "numerics/json_decimal.hpp"
#include "app/subcommands.hpp"
#include "verify/spec_json.hpp"
#include "numerics/decimal.hpp"
#include "verify/branch_and_bound.hpp"
#include "numerics/interrupt.hpp"
#include "verify/certificate_json.hpp"
#include "verify/distributed_cluster.hpp"
#include "verify/memory_budget.hpp"
#include "verify/result_json.hpp"

namespace sliver::app {

namespace {

struct VerifyOptions {
  std::string spec;
  bool json = false;
  int threads = 0;
  std::size_t max_boxes = 2'000'000;
  double min_width = 0;
  bool quiet = false;
  bool natural_only = false;
  std::string max_memory;
  std::string certificate;
};

int run_verify(const VerifyOptions& o) {
  verify::ItoProblem problem;
  verify::CompiledCondition condition;
  verify::CertifyOptions options;
  Json spec;
  try {
    spec = load_spec(o.spec);
    problem = verify::problem_from_json(spec);
    condition = verify::compile_condition(problem);
    options.max_memory = o.max_memory.empty() ? verify::default_memory_budget() : verify::parse_memory_size(o.max_memory);
  } catch (const std::exception& e) {
    std::cerr << "sliver verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  options.min_width = o.min_width > 0 ? o.min_width : problem.min_width;
  options.max_boxes = o.max_boxes;
  options.threads = o.threads;
  options.quiet = o.quiet;
  if (o.natural_only) options.enclosure = verify::EnclosureOptions::natural_only();
  verify::CertificateTree tree;
  if (!o.certificate.empty()) options.tree = &tree;
  options.distributed = true;
  const verify::CertifyResult r = verify::certify_ito_condition(problem, condition, options);
  if (verify::distributed::worker_rank()) return kExitOk;  // rank 0 prints the result
  throw_if_interrupted();  // an interrupted run writes and prints nothing
  if (!o.certificate.empty()) {
    try {
      verify::CertificateInfo info;
      info.command = "verify";
      info.claim = Json{{"status", verify::to_string(r.status)}};
      info.seconds = r.seconds;
      verify::write_file_atomically(o.certificate, dump_json(verify::certificate_json(spec, problem, tree, info), 1) + "\n");
    } catch (const std::exception& e) {
      std::cerr << "sliver verify: certificate: " << e.what() << "\n";
      return 1;
    }
  }
  if (o.json) {
    const std::string text = dump_json(verify::certify_result_json(problem, r), -1);
    throw_if_interrupted();
    std::cout << text << "\n";
  } else {
    std::cout << "status: " << verify::to_string(r.status) << "\n";
    if (r.status == verify::CertificateStatus::proved)
      std::cout << (r.lyapunov ? "Lyapunov certificate: decrease proved and V proved positive definite\n"
                               : "decrease condition only (V not proved positive definite: " + r.lyapunov_note + ")\n");
    if (r.status == verify::CertificateStatus::vacuous)
      std::cout << "vacuous: every box lies outside the region (it is empty), nothing was proved\n";
    if (!r.budget_exhausted.empty())
      std::cout << "budget exhausted: " << r.budget_exhausted << " (undecided boxes remain)\n";
    std::cout
              << "boxes: " << r.boxes.proved << " proved, " << r.boxes.refuted << " refuted, "
              << r.boxes.undecided << " undecided, " << r.boxes.discarded << " discarded\n"
              << "volume proved: " << format_double(r.volume_proved)
              << ", undecided: " << format_double(r.volume_undecided) << "\n";
    if (r.boxes.proved > 0) std::cout << "margin: " << format_double(r.margin) << "\n";
    if (r.witness) {
      std::cout << "witness:";
      const auto names = problem.variable_names();
      for (std::size_t i = 0; i < names.size(); ++i)
        std::cout << " " << names[i] << "=" << format_double(r.witness->point[i]);
      std::cout << " (F >= " << format_double(r.witness->value_lower) << ")\n";
    }
    std::cout << "seconds: " << format_double(r.seconds) << "\n";
  }
  return verify::certificate_exit_code(r.status);
}

}  // namespace

void add_verify_command(CLI::App& cli, Action& action) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = cli.add_subcommand("verify", "Prove L V < -q^T|x| over a state x parameter box (exit 0 proved, 10 refuted, 20 unknown, 30 vacuous)");
  cmd->add_option("spec", o->spec, "Spec JSON file, or builtin:NAME (" + builtin_spec_names() + ")")->required();
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(integer_in(0, kMaxThreads));
  cmd->add_option("--max-boxes", o->max_boxes, "Budget of boxes to process")
      ->default_val(2'000'000)
      ->check(integer_in(1, kMaxBoxes));
  cmd->add_option("--min-width", o->min_width, "Do not split sides narrower than this (default: the spec's min_width, else 1e-3)")
      ->check(positive_finite());
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->add_option("--max-memory", o->max_memory,
                  "Memory for queued boxes, bytes or with K/M/G suffix (default: half the physical memory); "
                  "when reached the rest stays undecided (unknown)");
  cmd->add_option("--certificate", o->certificate,
                  "Write a replayable certificate (the box tree with verdicts and witnesses) to this file; "
                  "`sliver check FILE` replays it");
  cmd->add_flag("--natural-only", o->natural_only, "Use only the natural interval extension (no affine, centered or Taylor form)");
  cmd->callback([&action, o] { action = [o] { return run_verify(*o); }; });
}

}  // namespace sliver::app
