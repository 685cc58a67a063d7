// sliver eval: interval and affine enclosures of an expression over a box, one at a time or as a
// JSON Lines batch (see docs/eval.md).
#include <fstream>
#include <iostream>

#include "app/eval_batch.hpp"
#include "numerics/json_input.hpp"
#include "app/subcommands.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/tape.hpp"

namespace sliver::app {
namespace {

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
    const Interval point = enclose_decimal(value);
    v.range = checked_range(v.name, point, point);
  }
  return v;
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
  std::size_t line_number = 0;
  // Each answer is flushed as soon as it is made: whatever happens later, the lines already answered
  // are out.
  while (std::getline(*in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::string out = batch_output_line(evaluate_batch_line(line, cache, line_number));
    out += '\n';
    std::cout << out << std::flush;
  }
  if (in->bad()) {
    std::cerr << "sliver eval: cannot read " << file << " (read error after line " << line_number << ")\n";
    return kExitBadInput;
  }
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
    const Enclosures e = evaluate_enclosures(tape, vars, arith);
    if (o.json) {
      std::cout << enclosures_json(e).dump() << "\n";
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
