// sliver eval: interval and affine enclosures of an expression over a box, one at a time or as a
// JSON Lines batch (see docs/eval.md).
#include <fstream>
#include <iostream>
#include <list>
#include <unordered_map>

#include "app/json_input.hpp"
#include "app/subcommands.hpp"
#include "numerics/affine.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/tape.hpp"

namespace sliver::app {
namespace {

enum class Arithmetic { interval, affine, both };

Arithmetic parse_arithmetic(const std::string& s) {
  if (s == "interval") return Arithmetic::interval;
  if (s == "affine") return Arithmetic::affine;
  if (s == "both") return Arithmetic::both;
  throw std::invalid_argument("arith must be interval, affine or both, not '" + s + "'");
}

struct Variable {
  std::string name;
  Interval range;
};

Interval checked_range(const std::string& name, const Interval& lo, const Interval& hi) {
  if (lo.lower() > hi.upper()) throw std::invalid_argument("variable '" + name + "': empty or inverted interval");
  return Interval(lo.lower(), hi.upper(), true);
}

// "x=[lo,hi]" or "x=value".
Variable parse_var_option(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--var expects name=[lo,hi], got '" + text + "'");
  Variable v;
  v.name = text.substr(0, eq);
  std::string value = text.substr(eq + 1);
  if (!value.empty() && value.front() == '[') {
    if (value.back() != ']') throw std::invalid_argument("--var " + v.name + ": missing ']'");
    const std::string inside = value.substr(1, value.size() - 2);
    const auto comma = inside.find(',');
    if (comma == std::string::npos) throw std::invalid_argument("--var " + v.name + ": expected [lo,hi]");
    const Interval lo = enclose_decimal(inside.substr(0, comma));
    const Interval hi = enclose_decimal(inside.substr(comma + 1));
    v.range = checked_range(v.name, lo, hi);
  } else {
    v.range = enclose_decimal(value);
  }
  return v;
}

// Compiled tapes by expression and variable names: batches often repeat an expression.
class TapeCache {
 public:
  const expr::Tape& get(const std::string& text, const std::vector<std::string>& names) {
    std::string key = text;
    for (const auto& n : names) key += '\n' + n;
    auto it = tapes_.find(key);
    if (it != tapes_.end()) return it->second;
    if (tapes_.size() >= 4096) tapes_.clear();
    expr::Tape tape = expr::Tape::compile({expr::parse_expression(text, names)}, static_cast<int>(names.size()));
    return tapes_.emplace(std::move(key), std::move(tape)).first->second;
  }

 private:
  std::unordered_map<std::string, expr::Tape> tapes_;
};

struct Enclosures {
  std::optional<Interval> interval, affine;
};

Enclosures evaluate(const expr::Tape& tape, const std::vector<Variable>& vars, Arithmetic arith) {
  thread_local expr::Workspace<Interval> interval_ws;
  thread_local expr::Workspace<Affine> affine_ws;
  Enclosures out;
  UpwardRounding up;
  if (arith != Arithmetic::affine) {
    std::vector<Interval> box(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) box[i] = vars[i].range;
    Interval r;
    tape.evaluate(box.data(), &r, interval_ws);
    out.interval = r;
  }
  if (arith != Arithmetic::interval) {
    AffineNoiseScope scope(vars.size() + 1);
    std::vector<Affine> inputs(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) inputs[i] = Affine::from_interval(vars[i].range, i + 1);
    Affine r;
    tape.evaluate(inputs.data(), &r, affine_ws);
    out.affine = r.to_interval();
  }
  return out;
}

Json bound_json(double v) {
  if (v == kInf) return "inf";
  if (v == -kInf) return "-inf";
  return v;
}

Json interval_json(const Interval& x) {
  if (is_empty(x)) return "empty";
  return Json::array({bound_json(x.lower()), bound_json(x.upper())});
}

Json result_json(const Enclosures& e) {
  Json out = Json::object();
  if (e.interval) out["interval"] = interval_json(*e.interval);
  if (e.affine) out["affine"] = interval_json(*e.affine);
  return out;
}

Json evaluate_line(const std::string& line, TapeCache& cache) {
  Json id = nullptr;
  try {
    const Json in = parse_json_keeping_decimals(line);
    if (!in.is_object()) throw std::invalid_argument("each line must be a JSON object");
    if (in.contains("id")) id = restore_numbers(in.at("id"));
    if (!in.contains("expr") || !in.at("expr").is_string() || is_decimal_number(in.at("expr")))
      throw std::invalid_argument("'expr' must be a string");
    Arithmetic arith = Arithmetic::both;
    if (in.contains("arith")) {
      if (!in.at("arith").is_string()) throw std::invalid_argument("'arith' must be a string");
      arith = parse_arithmetic(json_decimal_string(in.at("arith")));
    }
    std::vector<Variable> vars;
    std::vector<std::string> names;
    if (in.contains("vars")) {
      const Json& vs = in.at("vars");
      if (!vs.is_object()) throw std::invalid_argument("'vars' must be an object");
      for (const auto& [name, value] : vs.items()) {
        if (!value.is_array() || value.size() != 2)
          throw std::invalid_argument("variable '" + name + "': expected [lo, hi]");
        const Interval lo = json_enclosure(value[0], "variable '" + name + "'");
        const Interval hi = json_enclosure(value[1], "variable '" + name + "'");
        vars.push_back({name, checked_range(name, lo, hi)});
        names.push_back(name);
      }
    }
    const expr::Tape& tape = cache.get(json_decimal_string(in.at("expr")), names);
    Json out = Json::object();
    out["id"] = id;
    for (auto& [k, v] : result_json(evaluate(tape, vars, arith)).items()) out[k] = v;
    return out;
  } catch (const std::exception& e) {
    return Json{{"id", id}, {"error", e.what()}};
  }
}

int run_batch(const std::string& file) {
  std::ifstream file_stream;
  std::istream* in = &std::cin;
  if (file != "-") {
    file_stream.open(file);
    if (!file_stream) {
      std::cerr << "sliver eval: cannot read " << file << "\n";
      return kExitBadInput;
    }
    in = &file_stream;
  }
  std::ios::sync_with_stdio(false);
  TapeCache cache;
  std::string line;
  std::string out;
  while (std::getline(*in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out += evaluate_line(line, cache).dump();
    out += '\n';
    if (out.size() > (1u << 16)) {
      std::cout << out;
      out.clear();
    }
  }
  std::cout << out << std::flush;
  return kExitOk;
}

struct EvalOptions {
  std::string expression;
  std::vector<std::string> vars;
  std::string arith = "both";
  bool json = false;
  std::string batch;
};

int run_single(const EvalOptions& o) {
  try {
    if (o.expression.empty()) throw std::invalid_argument("give an expression or --batch FILE");
    const Arithmetic arith = parse_arithmetic(o.arith);
    std::vector<Variable> vars;
    std::vector<std::string> names;
    for (const auto& text : o.vars) {
      vars.push_back(parse_var_option(text));
      names.push_back(vars.back().name);
    }
    const expr::Tape tape =
        expr::Tape::compile({expr::parse_expression(o.expression, names)}, static_cast<int>(names.size()));
    const Enclosures e = evaluate(tape, vars, arith);
    if (o.json) {
      std::cout << result_json(e).dump() << "\n";
    } else {
      if (e.interval) std::cout << "interval: " << format_interval(*e.interval) << "\n";
      if (e.affine) std::cout << "affine:   " << format_interval(*e.affine) << "\n";
    }
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "sliver eval: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

void add_eval_command(CLI::App& cli, Action& action) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = cli.add_subcommand("eval", "Enclose an expression over a box in interval and affine arithmetic");
  cmd->add_option("expression", options->expression, "Expression, e.g. \"x*(1-x)\"");
  cmd->add_option("--var", options->vars, "Variable range name=[lo,hi] (or name=value); repeatable");
  cmd->add_option("--arith", options->arith, "interval, affine or both")->default_val("both");
  cmd->add_flag("--json", options->json, "Print one JSON object");
  cmd->add_option("--batch", options->batch, "JSON Lines file of cases ('-' for stdin)");
  cmd->callback([&action, options] {
    action = [options] { return options->batch.empty() ? run_single(*options) : run_batch(options->batch); };
  });
}

}  // namespace sliver::app
