// sliver tune SPEC.json [--json] [--quiet] [--seed N] [--algorithm NAME] [--threads N] [--out FILE]
//
// Gains in a box minimising an objective, each candidate sent through the verifier (synthesis/
// certified_tuning.hpp; spec and output in docs/synthesis.md). Exit codes: 0 a certified gain was
// found, 20 none of the candidates was certified (the best uncertified one is still reported), 2 bad
// input (one line on stderr), 1 the run failed (out of memory, an optimiser) or --out was not written.
#include <iostream>
#include <memory>
#include <optional>

#include "numerics/json_decimal.hpp"
#include "runtime/output_set.hpp"
#include "verify/memory_budget.hpp"
#include "app/option_checks.hpp"
#include "app/subcommands.hpp"
#include "app/tune_spec.hpp"
#include "numerics/decimal.hpp"

namespace sliver::app {
namespace {

constexpr int kExitNotCertified = 20;
constexpr int kExitFailed = 1;  // the run failed (out of memory, an optimiser) or --out was not written

struct TuneOptions {
  std::string spec, out;
  bool json = false, quiet = false;
  std::optional<std::int64_t> seed;
  std::string algorithm;  // empty: the spec's search.global
  int threads = 0;
  std::string max_memory;
};

Json gains_json(const TuneSpec& t, const Eigen::VectorXd& k) {
  Json g = Json::object();
  for (std::size_t i = 0; i < t.gains.size(); ++i) g[t.gains[i].name] = json_from_double(k[static_cast<Eigen::Index>(i)]);
  return g;
}

Json candidate_json(const TuneSpec& t, const synthesis::TunedCandidate& c) {
  Json j = Json::object();
  j["gains"] = gains_json(t, c.gains);
  j["origin"] = c.origin;
  j["objective"] = json_from_double(c.objective);
  j["search_objective"] = json_from_double(c.search_objective);
  if (t.objective.kind != synthesis::TuningObjectiveKind::certified_box)
    j["sample_violation"] = json_from_double(c.sample_violation);
  Json v = Json::object();
  v["status"] = verify::to_string(c.status);
  if (c.vacuous) v["vacuous"] = true;  // proved over an empty region: not certified
  v["lyapunov"] = c.lyapunov;          // decrease proved and V positive definite: certified
  v["boxes"] = Json{{"proved", c.boxes.proved},
                    {"refuted", c.boxes.refuted},
                    {"undecided", c.boxes.undecided},
                    {"discarded", c.boxes.discarded}};
  if (c.witness) {
    Json w = Json::object();
    const auto names = t.problem.variable_names();
    for (std::size_t i = 0; i < names.size(); ++i) w[names[i]] = json_from_double(c.witness->point[i]);
    w["value"] = json_from_double(c.witness->value_lower);
    v["witness"] = w;
  }
  j["verification"] = v;
  return j;
}

std::string objective_meaning(const TuneSpec& t) {
  switch (t.objective.kind) {
    case synthesis::TuningObjectiveKind::amplitude:
      return "rigorous upper bound of " + t.objective.description + " over the state x parameter box";
    case synthesis::TuningObjectiveKind::black_box: return t.objective.description + " (floating point)";
    case synthesis::TuningObjectiveKind::certified_box:
      return "minus the certified volume fraction of the paved parameters (rigorous)";
  }
  return "";
}

Json result_json(const TuneSpec& t, const synthesis::TuningResult& r) {
  Json out = Json::object();
  out["certified"] = r.best_certified.has_value();
  const auto chosen = r.best_certified ? r.best_certified : r.best_uncertified;
  out["gains"] = chosen ? gains_json(t, r.candidates[*chosen].gains) : Json(nullptr);
  out["objective"] = Json{{"kind", t.objective_kind},
                          {"meaning", objective_meaning(t)},
                          {"value", chosen ? json_from_double(r.candidates[*chosen].objective) : Json(nullptr)}};
  out["best_certified"] = r.best_certified ? candidate_json(t, r.candidates[*r.best_certified]) : Json(nullptr);
  out["best_uncertified"] = r.best_uncertified ? candidate_json(t, r.candidates[*r.best_uncertified]) : Json(nullptr);
  Json all = Json::array();
  for (const auto& c : r.candidates) all.push_back(candidate_json(t, c));
  out["candidates"] = all;
  const auto& s = t.options.search;
  out["search"] = Json{{"global", synthesis::to_string(s.global)},
                       {"local", synthesis::to_string(r.local)},
                       {"seed", s.seed},
                       {"evaluations", r.evaluations},
                       {"rounds", r.rounds},
                       {"samples", r.samples},
                       {"final_margin", json_from_double(r.final_margin)}};
  out["seconds"] = r.seconds;
  return out;
}

void print_summary(const TuneSpec& t, const synthesis::TuningResult& r) {
  auto line = [&](const char* label, const std::optional<std::size_t>& i) {
    std::cout << label;
    if (!i) {
      std::cout << "none\n";
      return;
    }
    const auto& c = r.candidates[*i];
    for (std::size_t g = 0; g < t.gains.size(); ++g)
      std::cout << (g ? ", " : "") << t.gains[g].name << " = " << format_double(c.gains[static_cast<Eigen::Index>(g)]);
    std::cout << "; objective " << format_double(c.objective) << " (" << c.origin << ", verifier "
              << verify::to_string(c.status) << (c.vacuous ? ", vacuous: the region is empty" : "") << ")\n";
  };
  std::cout << "objective: " << objective_meaning(t) << "\n";
  line("best certified:   ", r.best_certified);
  line("best uncertified: ", r.best_uncertified);
  std::cout << "search: " << synthesis::to_string(t.options.search.global) << " + "
            << synthesis::to_string(r.local) << ", " << r.evaluations << " evaluations, "
            << r.rounds << " rounds, " << r.candidates.size() << " candidates verified, " << r.samples
            << " sample points, " << format_double(r.seconds) << " s\n";
}

int run_tune(const TuneOptions& o) {
  TuneSpec t;
  try {
    std::string dir;
    t = tune_spec_from_json(load_tune_spec(o.spec, dir), dir);
    if (!o.algorithm.empty()) {
      const auto m = synthesis::global_method_from_name(o.algorithm == "de" ? "DE" : o.algorithm);
      if (!m)
        throw std::invalid_argument("--algorithm: unknown global method '" + o.algorithm +
                                    "' (de, GN_ISRES, GN_ESCH, GN_CRS2_LM, GN_DIRECT_L)");
      t.options.search.global = *m;
    }
    if (o.seed) {
      if (*o.seed < 0) throw std::invalid_argument("--seed must be >= 0");
      t.options.search.seed = static_cast<std::uint64_t>(*o.seed);
    }
    t.options.threads = o.threads;
    if (!o.max_memory.empty()) t.options.verify_memory = verify::parse_memory_size(o.max_memory);
  } catch (const std::exception& e) {
    std::cerr << "sliver tune: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!o.quiet) t.options.progress = [](const std::string& s) { std::cerr << "tune: " << s << "\n"; };
  synthesis::TuningResult r;
  try {
    r = synthesis::tune_certified_gains(t.problem, t.gains, t.objective, t.options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "sliver tune: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "sliver tune: out of memory\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "sliver tune: " << e.what() << "\n";
    return kExitFailed;
  }
  const Json out = result_json(t, r);
  if (!o.out.empty()) {
    try {
      runtime::write_file_atomic(o.out, out.dump(2) + "\n");
    } catch (const std::exception& e) {
      std::cerr << "sliver tune: " << e.what() << "\n";
      return kExitFailed;
    }
  }
  if (o.json)
    std::cout << out.dump() << "\n";
  else
    print_summary(t, r);
  return r.best_certified ? kExitOk : kExitNotCertified;
}

}  // namespace

void add_tune_command(CLI::App& cli, Action& action) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "tune", "Tune gains in a box for an objective; every candidate is re-checked by the verifier (exit 0 certified, 20 not)");
  cmd->add_option("spec", o->spec, "Tuning spec JSON file, or builtin:NAME (" + builtin_tune_spec_names() + ")")
      ->required();
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->add_option("--seed", o->seed, "Seed of the global search (default: the spec's, else 1)");
  cmd->add_option("--algorithm", o->algorithm,
                  "Global search (overrides the spec's search.global): de (differential evolution "
                  "DE/rand/1/bin, pagmo2) or GN_ISRES, GN_ESCH, GN_CRS2_LM, GN_DIRECT_L");
  cmd->add_option("--threads", o->threads, "Verifier threads (default: all cores; the answer does not depend on it)")
      ->check(integer_in(0, kMaxThreads));
  cmd->add_option("--out", o->out, "Also write the JSON result to this file (atomically)");
  cmd->add_option("--max-memory", o->max_memory,
                  "Memory for each verification's queued boxes, bytes or with K/M/G suffix (default: half the physical memory)");
  cmd->callback([&action, o] { action = [o] { return run_tune(*o); }; });
}

}  // namespace sliver::app
