// sliver pave: pave parameter boxes into certified / refuted / undecided boxes, with JSON and a picture.
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/builtin_specs.hpp"
#include "app/option_checks.hpp"
#include "numerics/json_decimal.hpp"
#include "app/pave_plot.hpp"
#include "app/pave_request.hpp"
#include "app/subcommands.hpp"
#include "verify/spec_json.hpp"
#include "numerics/decimal.hpp"
#include "numerics/interrupt.hpp"
#include "verify/distributed_cluster.hpp"
#include "verify/memory_budget.hpp"
#include "verify/paver.hpp"
#include "verify/certificate_json.hpp"
#include "runtime/output_set.hpp"
#include "verify/positive_definite.hpp"
#include "verify/result_json.hpp"

namespace sliver::app {

namespace {

struct PaveCliOptions {
  std::string spec;
  std::string over;
  std::string axes;
  std::string out;
  double min_width = 0;
  double state_min_width = 0;
  int threads = 0;
  bool json = false;
  bool quiet = false;
  std::string max_memory;
  std::string certificate;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw std::invalid_argument("empty name in '" + text + "'");
    names.push_back(item);
  }
  return names;
}

Json pave_json(const verify::ItoProblem& problem, const std::vector<std::string>& over,
               const verify::PaveResult& r, const verify::PositiveDefiniteResult& lyapunov) {
  Json boxes = Json::array();
  for (const auto& b : r.boxes) {
    Json item = Json::object();
    Json box = Json::object();
    for (std::size_t k = 0; k < over.size(); ++k) box[over[k]] = json_from_interval(b.box[k]);
    item["box"] = box;
    item["class"] = verify::to_string(b.cls);
    if (b.cls == verify::PaveClass::certified)
      item["margin"] = b.margin > -kInf ? json_from_double(b.margin) : Json(nullptr);
    if (b.witness) {
      Json w = verify::witness_json(problem, *b.witness);
      w["for_whole_box"] = b.witness_for_whole_box;
      item["witness"] = w;
    }
    boxes.push_back(item);
  }
  Json out = Json::object();
  out["over"] = over;
  // Certified boxes are Lyapunov certificates only when V is positive definite over the whole box.
  out["lyapunov"] = lyapunov.proved;
  if (!lyapunov.proved) out["lyapunov_note"] = lyapunov.reason;
  out["counts"] = Json{{"certified", r.certified}, {"refuted", r.refuted}, {"undecided", r.undecided},
                       {"vacuous", r.vacuous}};
  out["volume_fraction"] = Json{{"certified", json_from_double(r.volume_certified)},
                                {"refuted", json_from_double(r.volume_refuted)},
                                {"undecided", json_from_double(r.volume_undecided)},
                                {"vacuous", json_from_double(r.volume_vacuous)}};
  if (r.memory_exhausted) out["budget_exhausted"] = "memory";
  out["boxes"] = boxes;
  out["seconds"] = json_from_double(r.seconds);
  return out;
}

// Certified boxes of a 1D paving merged into maximal intervals.
std::vector<Interval> certified_runs(const verify::PaveResult& r) {
  std::vector<Interval> cert;
  for (const auto& b : r.boxes)
    if (b.cls == verify::PaveClass::certified) cert.push_back(b.box[0]);
  std::sort(cert.begin(), cert.end(), [](const Interval& a, const Interval& b) { return a.lower() < b.lower(); });
  std::vector<Interval> runs;
  for (const Interval& c : cert) {
    if (!runs.empty() && runs.back().upper() >= c.lower())
      runs.back() = Interval(runs.back().lower(), std::max(runs.back().upper(), c.upper()), true);
    else
      runs.push_back(c);
  }
  return runs;
}

int run_pave(const PaveCliOptions& o) {
  verify::ItoProblem problem;
  verify::CompiledCondition condition;
  verify::PaveOptions options;
  std::vector<std::string> over, axes_names;
  std::vector<std::size_t> axes;
  Json spec;
  try {
    spec = load_spec(o.spec);
    problem = verify::problem_from_json(spec);
    condition = verify::compile_condition(problem);
    over = split_names(o.over);
    options = pave_options_for(problem, over, o.min_width, o.state_min_width);
    axes_names = o.axes.empty() ? std::vector<std::string>(over.begin(), over.begin() + std::min<std::size_t>(2, over.size()))
                                : split_names(o.axes);
    if (axes_names.empty() || axes_names.size() > 2) throw std::invalid_argument("--axes takes one or two names");
    for (const auto& a : axes_names) {
      const auto it = std::find(over.begin(), over.end(), a);
      if (it == over.end()) throw std::invalid_argument("--axes: '" + a + "' is not among --over");
      axes.push_back(static_cast<std::size_t>(it - over.begin()));
    }
    options.threads = o.threads;
    options.quiet = o.quiet;
    options.max_memory = o.max_memory.empty() ? verify::default_memory_budget() : verify::parse_memory_size(o.max_memory);
    if (!o.out.empty()) runtime::ensure_directory(o.out);
  } catch (const std::exception& e) {
    std::cerr << "sliver pave: " << e.what() << "\n";
    return kExitBadInput;
  }
  verify::CertificateTree tree;
  if (!o.certificate.empty()) {
    // The paver's per-box state trees are not sent between ranks: a certificate needs one process.
    if (verify::distributed::Cluster::launched_by_mpi() && verify::distributed::Cluster::get() != nullptr &&
        verify::distributed::Cluster::get()->size() > 1) {
      std::cerr << "sliver pave: --certificate is not available under mpirun with more than one rank\n";
      return kExitBadInput;
    }
    options.tree = &tree;
  }
  options.distributed = true;
  const verify::PaveResult r = verify::pave_parameters(problem, condition, options);
  if (verify::distributed::worker_rank()) return kExitOk;  // rank 0 prints and writes the result
  throw_if_interrupted();  // an interrupted run writes and prints nothing
  if (!o.certificate.empty()) {
    try {
      verify::CertificateInfo info;
      info.command = "pave";
      info.paved = over;
      info.claim = Json{{"certified", r.certified}, {"refuted", r.refuted}, {"undecided", r.undecided},
                        {"vacuous", r.vacuous}};
      info.seconds = r.seconds;
      verify::write_file_atomically(o.certificate, dump_json(verify::certificate_json(spec, problem, tree, info), 1) + "\n");
    } catch (const std::exception& e) {
      std::cerr << "sliver pave: certificate: " << e.what() << "\n";
      return 1;
    }
  }
  verify::PositiveDefiniteOptions pd;
  pd.min_width = options.min_width;
  pd.threads = options.threads;
  const verify::PositiveDefiniteResult lyapunov = verify::prove_positive_definite(problem, pd);
  const Json j = pave_json(problem, over, r, lyapunov);
  throw_if_interrupted();
  if (!o.out.empty()) {
    try {
      // The whole set (pave.json, data, script, pictures) appears at once, or not at all.
      runtime::OutputSet set(o.out);
      set.write("pave.json", dump_json(j, 1) + "\n");
      plot_paving(r, over, axes, set.staging());
      set.commit();
    } catch (const std::exception& e) {
      std::cerr << "sliver pave: " << e.what() << "\n";
      return 1;
    }
  }
  if (o.json) {
    // A large paving takes a while to serialise: a signal meanwhile still leaves stdout empty.
    const std::string text = dump_json(j, -1);
    throw_if_interrupted();
    std::cout << text << "\n";
  } else {
    std::cout << "paved " << o.over << ": " << r.certified << " certified, " << r.refuted << " refuted, "
              << r.undecided << " undecided, " << r.vacuous << " vacuous boxes\n"
              << "volume certified: " << format_double(r.volume_certified)
              << ", refuted: " << format_double(r.volume_refuted)
              << ", undecided: " << format_double(r.volume_undecided) << "\n"
              << (lyapunov.proved ? "certified boxes are Lyapunov certificates (V proved positive definite)\n"
                                  : "certified boxes prove the decrease condition only (V not proved positive definite: " +
                                        lyapunov.reason + ")\n");
    if (r.memory_exhausted) std::cout << "budget exhausted: memory (undecided boxes remain)\n";
    if (over.size() == 1)
      for (const Interval& run : certified_runs(r)) std::cout << "certified " << over[0] << " in " << format_interval(run) << "\n";
    if (!o.out.empty()) std::cout << "wrote " << (std::filesystem::path(o.out) / "pave.png").string() << "\n";
    std::cout << "seconds: " << format_double(r.seconds) << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_pave_command(CLI::App& cli, Action& action) {
  auto o = std::make_shared<PaveCliOptions>();
  CLI::App* cmd = cli.add_subcommand("pave", "Pave parameter boxes into certified, refuted and undecided sets");
  cmd->add_option("spec", o->spec, "Spec JSON file, or builtin:NAME (" + builtin_spec_names() + ")")->required();
  cmd->add_option("--over", o->over, "Comma-separated parameters to pave")->required();
  cmd->add_option("--min-width", o->min_width, "Do not split paved sides narrower than this (default: 1/100 of the widest)")
      ->check(positive_finite());
  cmd->add_option("--state-min-width", o->state_min_width, "Minimum width of state sides (default: the spec's min_width)")
      ->check(positive_finite());
  cmd->add_option("--out", o->out, "Directory for pave.json, pave.png, pave.svg");
  cmd->add_option("--axes", o->axes, "One or two paved parameters for the picture (default: the first two)");
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(integer_in(0, kMaxThreads));
  cmd->add_flag("--json", o->json, "Print the paving as JSON");
  cmd->add_option("--certificate", o->certificate,
                  "Write a replayable certificate (the paving and state trees with verdicts and witnesses) to "
                  "this file; `sliver check FILE` replays it");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->add_option("--max-memory", o->max_memory,
                  "Memory for paver boxes, bytes or with K/M/G suffix (default: half the physical memory); "
                  "when reached the rest stays undecided");
  cmd->callback([&action, o] { action = [o] { return run_pave(*o); }; });
}

}  // namespace sliver::app
