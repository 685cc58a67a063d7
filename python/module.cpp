// _sliver: the C++ core of the sliver Python module (python/sliver/__init__.py wraps it). Every
// function calls the library entry points the command line calls (eval, verify, pave, synth,
// simulate, reproduce); this file only converts between Python/NumPy and C++ values. Long runs
// release the GIL. std::invalid_argument (bad input, the CLI's one-line message) becomes ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <complex>
#include <string>
#include <vector>

#include "app/builtin_specs.hpp"
#include "app/eval_batch.hpp"
#include "app/pave_request.hpp"
#include "app/synth_robust_lyap.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/json_decimal.hpp"
#include "numerics/json_input.hpp"
#include "runtime/output_set.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"
#include "runtime/simulate_run.hpp"
#include "synthesis/gains.hpp"
#include "synthesis/lyapunov.hpp"
#include "synthesis/riccati.hpp"
#include "synthesis/undecided.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/memory_budget.hpp"
#include "verify/paver.hpp"
#include "verify/positive_definite.hpp"
#include "verify/result_json.hpp"
#include "verify/spec_json.hpp"

namespace py = pybind11;
using namespace sliver;

namespace {

// ---- Interval -------------------------------------------------------------------------------------

// A Python number is the double it holds (exact); a string is a decimal, enclosed outward.
Interval to_interval(const py::handle& v, const std::string& what) {
  if (py::isinstance<Interval>(v)) return v.cast<Interval>();
  if (py::isinstance<py::str>(v)) return enclose_decimal(v.cast<std::string>());
  if (py::isinstance<py::bool_>(v)) throw std::invalid_argument(what + ": expected a number, got a bool");
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
    const py::object i = py::reinterpret_borrow<py::object>(v);
    if (py::isinstance<py::int_>(v)) {
      // Integers beyond 2^53 are enclosed through their decimal text, not rounded.
      return enclose_decimal(py::str(i).cast<std::string>());
    }
    const double d = i.cast<double>();
    if (std::isnan(d)) throw std::invalid_argument(what + ": NaN is not a number");
    return Interval(d, d, true);
  }
  throw std::invalid_argument(what + ": expected a number, a decimal string or an Interval");
}

// A range: an Interval, a number, a decimal string, or a pair (lo, hi) of those.
Interval to_range(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    if (s.size() != 2) throw std::invalid_argument("variable '" + name + "': expected (lo, hi)");
    return app::checked_range(name, to_interval(s[0], name), to_interval(s[1], name));
  }
  const Interval x = to_interval(v, name);
  if (is_empty(x)) return x;
  return app::checked_range(name, x, x);
}

// An interval is a set of reals: [inf, inf] and [-inf, -inf] contain none and are refused.
Interval real_interval(const Interval& l, const Interval& h) {
  if (l.lower() > h.upper()) throw std::invalid_argument("Interval: lo > hi");
  if (l.lower() == kInf || h.upper() == -kInf)
    throw std::invalid_argument("Interval: [inf, inf] and [-inf, -inf] contain no real number");
  return Interval(l.lower(), h.upper(), true);
}

Interval make_interval(const py::object& lo, const py::object& hi) {
  return real_interval(to_interval(lo, "lo"), to_interval(hi, "hi"));
}

template <typename F>
Interval up(F f) {
  UpwardRounding r;
  return f();
}

std::string interval_repr(const Interval& x) { return "Interval(" + format_interval(x) + ")"; }

// ---- matrices -------------------------------------------------------------------------------------

// An array (point data, doubles exact) or a pair (lo, hi) of arrays (interval data).
IntervalMatrix to_interval_matrix(const py::object& v, const std::string& name) {
  if (py::isinstance<py::tuple>(v) && py::len(v) == 2) {
    const py::tuple t = v.cast<py::tuple>();
    const Eigen::MatrixXd lo = t[0].cast<Eigen::MatrixXd>(), hi = t[1].cast<Eigen::MatrixXd>();
    if (lo.rows() != hi.rows() || lo.cols() != hi.cols())
      throw std::invalid_argument(name + ": lo and hi have different shapes");
    IntervalMatrix m(lo.rows(), lo.cols());
    for (Eigen::Index i = 0; i < lo.rows(); ++i)
      for (Eigen::Index j = 0; j < lo.cols(); ++j) {
        if (!(lo(i, j) <= hi(i, j))) throw std::invalid_argument(name + ": lo > hi (or NaN) at [" + std::to_string(i) + "][" + std::to_string(j) + "]");
        m(i, j) = Interval(lo(i, j), hi(i, j), true);
      }
    return m;
  }
  Eigen::MatrixXd a;
  try {
    a = v.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    throw std::invalid_argument(name + ": expected a 2-D array of numbers or a pair (lo, hi) of them");
  }
  IntervalMatrix m(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (std::isnan(a(i, j))) throw std::invalid_argument(name + ": NaN entry");
      m(i, j) = Interval(a(i, j), a(i, j), true);
    }
  return m;
}

Eigen::MatrixXd to_matrix(const py::object& v, const std::string& name) {
  Eigen::MatrixXd a;
  try {
    a = v.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    throw std::invalid_argument(name + ": expected a 2-D array of numbers");
  }
  if (!a.allFinite()) throw std::invalid_argument(name + ": entries must be finite");
  return a;
}

py::tuple enclosure_pair(const IntervalMatrix& m) {
  Eigen::MatrixXd lo(m.rows(), m.cols()), hi(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      lo(i, j) = m(i, j).lower();
      hi(i, j) = m(i, j).upper();
    }
  return py::make_tuple(lo, hi);
}

std::vector<std::complex<double>> to_poles(const py::object& v, const std::string& name) {
  std::vector<std::complex<double>> poles;
  for (const py::handle p : v) {
    const std::complex<double> c = p.cast<std::complex<double>>();
    if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) throw std::invalid_argument(name + ": poles must be finite");
    poles.push_back(c);
  }
  return poles;
}

py::dict solution_dict(const char* name, const Eigen::MatrixXd& x, const IntervalMatrix& enclosure, bool verified,
                       double max_rel_width, Certainty pd, double residual) {
  py::dict d;
  d[name] = x;
  d["enclosure"] = enclosure_pair(enclosure);
  d["verified"] = verified;
  d["max_rel_width"] = max_rel_width;
  d["positive_definite"] = to_string(pd);
  d["residual"] = residual;
  return d;
}

// ---- specs ----------------------------------------------------------------------------------------

// "builtin:NAME", a JSON text (what the Python side makes of a dict), or a file path.
Json spec_from_text(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') return parse_json_keeping_decimals(text);
  return app::load_spec(text);
}

py::object json_to_py(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
py::object json_to_py(const Json& j) { return py::module_::import("json").attr("loads")(dump_json(restore_numbers(j), -1)); }

py::object witness_py(const verify::ItoProblem& problem, const verify::Witness& w) {
  py::dict d;
  d["point"] = py::array_t<double>(static_cast<py::ssize_t>(w.point.size()), w.point.data());
  d["names"] = problem.variable_names();
  d["value_lower"] = w.value_lower;
  return d;
}

std::size_t memory_budget(const std::string& text) {
  return text.empty() ? verify::default_memory_budget() : verify::parse_memory_size(text);
}

py::dict verify_spec(const std::string& spec, int threads, std::size_t max_boxes, double min_width, bool natural_only,
                     const std::string& max_memory) {
  const verify::ItoProblem problem = verify::problem_from_json(spec_from_text(spec));
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::CertifyOptions options;
  options.max_memory = memory_budget(max_memory);
  options.min_width = min_width > 0 ? min_width : problem.min_width;
  options.max_boxes = max_boxes;
  options.threads = threads;
  options.quiet = true;
  if (natural_only) options.enclosure = sliver::verify::EnclosureOptions::natural_only();
  verify::CertifyResult r;
  {
    py::gil_scoped_release release;
    r = verify::certify_ito_condition(problem, condition, options);
  }
  py::dict d;
  d["status"] = verify::to_string(r.status);
  d["exit_code"] = verify::certificate_exit_code(r.status);
  d["lyapunov"] = r.lyapunov;
  d["lyapunov_note"] = r.lyapunov_note;
  d["counts"] = py::dict(py::arg("proved") = r.boxes.proved, py::arg("refuted") = r.boxes.refuted,
                         py::arg("undecided") = r.boxes.undecided, py::arg("discarded") = r.boxes.discarded);
  d["volume_proved"] = r.volume_proved;
  d["volume_undecided"] = r.volume_undecided;
  d["margin"] = r.margin;
  d["witness"] = r.witness ? witness_py(problem, *r.witness) : py::none();
  d["budget_exhausted"] = r.budget_exhausted;
  d["seconds"] = r.seconds;
  d["variables"] = problem.variable_names();
  d["json"] = json_to_py(verify::certify_result_json(problem, r));
  return d;
}

py::dict pave_spec(const std::string& spec, const std::vector<std::string>& over, double min_width,
                   double state_min_width, int threads, const std::string& max_memory) {
  const verify::ItoProblem problem = verify::problem_from_json(spec_from_text(spec));
  const verify::CompiledCondition condition = verify::compile_condition(problem);
  verify::PaveOptions options = app::pave_options_for(problem, over, min_width, state_min_width);
  options.threads = threads;
  options.quiet = true;
  options.max_memory = memory_budget(max_memory);
  verify::PaveResult r;
  verify::PositiveDefiniteResult lyapunov;
  {
    py::gil_scoped_release release;
    r = verify::pave_parameters(problem, condition, options);
    verify::PositiveDefiniteOptions pd;
    pd.min_width = options.min_width;
    pd.threads = options.threads;
    lyapunov = verify::prove_positive_definite(problem, pd);
  }
  const auto n = static_cast<py::ssize_t>(r.boxes.size()), k = static_cast<py::ssize_t>(over.size());
  py::array_t<double> lo({n, k}), hi({n, k}), margin(n);
  py::list classes, witnesses;
  auto l = lo.mutable_unchecked<2>();
  auto h = hi.mutable_unchecked<2>();
  auto m = margin.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const verify::PavedBox& b = r.boxes[static_cast<std::size_t>(i)];
    for (py::ssize_t j = 0; j < k; ++j) {
      l(i, j) = b.box[static_cast<std::size_t>(j)].lower();
      h(i, j) = b.box[static_cast<std::size_t>(j)].upper();
    }
    m(i) = b.cls == verify::PaveClass::certified && b.margin > -kInf ? b.margin : std::nan("");
    classes.append(verify::to_string(b.cls));
    if (b.witness) {
      py::dict w = witness_py(problem, *b.witness);
      w["for_whole_box"] = b.witness_for_whole_box;
      witnesses.append(w);
    } else {
      witnesses.append(py::none());
    }
  }
  py::dict d;
  d["over"] = over;
  d["lo"] = lo;
  d["hi"] = hi;
  d["classes"] = classes;
  d["margins"] = margin;
  d["witnesses"] = witnesses;
  d["counts"] = py::dict(py::arg("certified") = r.certified, py::arg("refuted") = r.refuted,
                         py::arg("undecided") = r.undecided, py::arg("vacuous") = r.vacuous);
  d["volume_fraction"] = py::dict(py::arg("certified") = r.volume_certified, py::arg("refuted") = r.volume_refuted,
                                  py::arg("undecided") = r.volume_undecided, py::arg("vacuous") = r.volume_vacuous);
  d["lyapunov"] = lyapunov.proved;
  d["lyapunov_note"] = lyapunov.proved ? std::string() : lyapunov.reason;
  d["budget_exhausted"] = r.memory_exhausted ? "memory" : "";
  d["seconds"] = r.seconds;
  return d;
}

// ---- synthesis ------------------------------------------------------------------------------------

py::dict synth_lyap(const py::object& a, const py::object& q, const std::string& form_text) {
  LyapunovForm form;
  if (form_text == "AtP+PA") form = LyapunovForm::AtP_PA;
  else if (form_text == "AP+PAt") form = LyapunovForm::AP_PAt;
  else throw std::invalid_argument("form must be \"AtP+PA\" or \"AP+PAt\"");
  const IntervalMatrix am = to_interval_matrix(a, "A"), qm = to_interval_matrix(q, "Q");
  LyapunovResult r;
  {
    py::gil_scoped_release release;
    r = solve_lyapunov(am, qm, form);
  }
  py::dict d = solution_dict("P", r.P, r.enclosure, r.verified, r.max_rel_width, r.positive_definite, r.residual);
  d["form"] = form_text;
  return d;
}

py::dict synth_care(const py::object& a, const py::object& b, const py::object& q, const py::object& r,
                    const py::object& c) {
  if (!b.is_none() && !c.is_none()) throw std::invalid_argument("give \"B\" (LQR) or \"C\" (the dual LQE form), not both");
  if (b.is_none() && c.is_none()) throw std::invalid_argument("missing field \"B\"");
  const IntervalMatrix am = to_interval_matrix(a, "A"), qm = to_interval_matrix(q, "Q"), rm = to_interval_matrix(r, "R");
  const bool dual = b.is_none();
  const IntervalMatrix bc = to_interval_matrix(dual ? c : b, dual ? "C" : "B");
  CareResult care;
  Eigen::MatrixXd l;
  {
    py::gil_scoped_release release;
    if (dual) {
      const LqeResult e = lqe_gain(am, bc, qm, rm);
      care = e.care;
      l = e.L;
    } else {
      care = solve_care(am, bc, qm, rm);
    }
  }
  py::dict d = solution_dict("X", care.X, care.enclosure, care.verified, care.max_rel_width, care.positive_definite,
                             care.residual);
  d["stabilizing"] = to_string(care.stabilizing);
  if (dual) d["L"] = l;
  else d["K"] = care.K;
  d["hamiltonian_margin"] = care.hamiltonian_margin;
  return d;
}

py::dict synth_dnn_riccati(const py::object& a, const py::object& r, const py::object& q) {
  const IntervalMatrix am = to_interval_matrix(a, "A"), rm = to_interval_matrix(r, "R"), qm = to_interval_matrix(q, "Q");
  DnnRiccatiResult res;
  {
    py::gil_scoped_release release;
    res = solve_dnn_riccati(am, rm, qm);
  }
  py::dict d;
  if (res.feasible == Certainty::proved)
    d = solution_dict("P", res.P, res.enclosure, res.verified, res.max_rel_width, res.positive_definite, res.residual);
  d["status"] = res.feasible == Certainty::proved ? "feasible" : res.feasible == Certainty::refuted ? "infeasible" : "unknown";
  d["feasible"] = res.feasible == Certainty::unknown ? py::object(py::none()) : py::object(py::bool_(res.feasible == Certainty::proved));
  d["reason"] = res.reason;
  d["margin"] = res.margin;
  if (res.feasible == Certainty::proved) d["stabilizing"] = to_string(res.stabilizing);
  return d;
}

py::dict synth_place(const py::object& a, const py::object& b, const py::object& poles, const py::object& c,
                     const py::object& observer_poles) {
  NearestRounding nearest;
  const Eigen::MatrixXd am = to_matrix(a, "A");
  if (b.is_none() && (c.is_none() || observer_poles.is_none()))
    throw std::invalid_argument("missing field \"B\" (or \"C\" with \"observer_poles\")");
  if (b.is_none() && !poles.is_none()) throw std::invalid_argument("\"poles\" needs \"B\"");
  if (!b.is_none() && poles.is_none()) throw std::invalid_argument("missing field \"poles\"");
  if (!observer_poles.is_none() && c.is_none()) throw std::invalid_argument("\"observer_poles\" needs \"C\"");
  py::dict d;
  Eigen::MatrixXd cm;
  if (!c.is_none()) cm = to_matrix(c, "C");
  if (!b.is_none()) {
    const Eigen::MatrixXd bm = to_matrix(b, "B");
    const PlaceResult r = place_poles(am, bm, to_poles(poles, "poles"));
    d["K"] = r.K;
    d["method"] = r.method;
    d["closed_loop_poles"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(r.achieved.size()), r.achieved.data());
    d["max_pole_error"] = r.max_pole_error;
    if (!c.is_none() && cm.rows() == bm.cols()) d["S"] = static_feedforward(am, bm, cm, r.K);
  }
  if (!c.is_none() && !observer_poles.is_none()) d["L"] = place_observer(am, cm, to_poles(observer_poles, "observer_poles"));
  return d;
}

py::dict synth_robust_lyap(const std::string& spec_text) {
  const Json spec = parse_json_keeping_decimals(spec_text);
  if (!spec.is_object()) throw std::invalid_argument("the spec must be a JSON object");
  app::RobustLyapSpecResult solved;
  {
    py::gil_scoped_release release;
    solved = app::solve_robust_lyap_spec(spec);
  }
  const RobustLyapunovResult& r = solved.result;
  py::dict d;
  d["proved"] = r.proved;
  d["status"] = r.status;
  d["reason"] = r.reason;
  d["variant"] = r.variant == RobustLyapunovVariant::state_feedback ? "state_feedback"
                 : r.variant == RobustLyapunovVariant::observer     ? "observer"
                                                                    : "lyapunov";
  d["vertices"] = solved.vertices;
  d["P"] = r.p;
  if (r.variant == RobustLyapunovVariant::state_feedback) d["k"] = r.gain;
  if (r.variant == RobustLyapunovVariant::observer) d["H_p"] = r.gain;
  d["margin"] = r.margin;
  d["P_min_eigenvalue"] = r.p_min_eigenvalue;
  d["worst_vertex"] = r.worst_vertex;
  d["solver_status"] = r.solver_status;
  d["solver_iterations"] = r.solver_iterations;
  return d;
}

// ---- runtime --------------------------------------------------------------------------------------

py::dict simulate_scenario(const std::string& text, const std::string& out, std::size_t certify_boxes, bool allow_long) {
  const nlohmann::json scenario = runtime::parse_scenario_text(text);
  runtime::SimulateOutcome outcome;
  {
    py::gil_scoped_release release;
    runtime::OutputSet set(out);
    outcome = runtime::simulate_to_directory(scenario, set.staging().string(), false, certify_boxes, allow_long);
    set.commit();
  }
  py::dict d;
  d["diverged"] = outcome.diverged;
  d["message"] = outcome.message;
  d["files"] = outcome.files;
  d["warnings"] = outcome.warnings;
  d["summary"] = json_to_py(outcome.summary);
  return d;
}

py::dict reproduce_experiment(const std::string& name, const std::string& out, bool plots, std::size_t certify_boxes) {
  if (!runtime::is_reproduce_name(name)) {
    std::string known;
    for (const auto& n : runtime::reproduce_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown experiment \"" + name + "\" (" + known + ")");
  }
  runtime::ReproduceOptions options;
  options.plots = plots;
  options.certify_boxes = certify_boxes;
  runtime::ReproduceReport report;
  {
    py::gil_scoped_release release;
    runtime::OutputSet set(out);
    report = runtime::reproduce(name, set.staging().string(), options);
    set.commit();
  }
  py::dict d;
  d["report"] = json_to_py(runtime::report_json(report));
  d["table"] = runtime::format_table(report);
  d["warnings"] = report.warnings;
  return d;
}

}  // namespace

PYBIND11_MODULE(_sliver, m) {
  m.doc() = "C++ core of the sliver module (use the sliver package)";
  py::register_exception<NoStabilizingSolution>(m, "NoStabilizingSolution", PyExc_RuntimeError);
  py::register_exception<UndecidedAnswer>(m, "UndecidedAnswer", PyExc_RuntimeError);
  // Bad scenarios are bad input, as for `sliver simulate` (exit 2).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const runtime::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const expr::ExpressionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Interval>(m, "Interval", "Closed interval [inf, sup] of doubles; every operation rounds outward")
      .def(py::init([](const py::object& x) {
             const Interval v = to_interval(x, "Interval");
             return is_empty(v) ? v : real_interval(v, v);
           }), py::arg("x"))
      .def(py::init(&make_interval), py::arg("lo"), py::arg("hi"))
      .def_property_readonly("inf", [](const Interval& x) { return x.lower(); })
      .def_property_readonly("sup", [](const Interval& x) { return x.upper(); })
      .def_property_readonly("mid", [](const Interval& x) { return midpoint(x); })
      .def_property_readonly("width", [](const Interval& x) { return up([&] { return Interval(width(x)); }).upper(); })
      .def("is_empty", [](const Interval& x) { return is_empty(x); })
      .def("__contains__", [](const Interval& x, const py::object& v) {
        const Interval y = to_interval(v, "value");
        return is_subset(y, x);
      })
      .def("__repr__", &interval_repr)
      .def("__str__", [](const Interval& x) { return format_interval(x); })
      .def("__eq__", [](const Interval& x, const Interval& y) {
        return (is_empty(x) && is_empty(y)) || (x.lower() == y.lower() && x.upper() == y.upper());
      })
      .def("__hash__", [](const Interval& x) { return py::hash(py::make_tuple(x.lower(), x.upper())); })
      .def("__neg__", [](const Interval& x) { return up([&] { return -x; }); })
      .def("__abs__", [](const Interval& x) { return up([&] { return abs(x); }); })
      .def("__add__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return x + b; }); })
      .def("__radd__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return b + x; }); })
      .def("__sub__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return x - b; }); })
      .def("__rsub__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return b - x; }); })
      .def("__mul__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return x * b; }); })
      .def("__rmul__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return b * x; }); })
      .def("__truediv__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return x / b; }); })
      .def("__rtruediv__", [](const Interval& x, const py::object& y) { const Interval b = to_interval(y, "operand"); return up([&] { return b / x; }); })
      .def("__pow__", [](const Interval& x, const py::object& y) {
        if (py::isinstance<py::int_>(y) && !py::isinstance<py::bool_>(y)) {
          const long n = y.cast<long>();
          if (n < -1000000 || n > 1000000) throw std::invalid_argument("integer exponent out of range");
          return up([&] { return pow_int(x, static_cast<int>(n)); });
        }
        const Interval b = to_interval(y, "exponent");
        return up([&] { return pow(x, b); });
      });

  m.def("hull", [](const Interval& x, const Interval& y) { return hull(x, y); });
  m.def("intersect", [](const Interval& x, const Interval& y) { return intersect(x, y); });
  m.def("pi", [] { return pi_interval(); });
#define SLIVER_UNARY(name, fn) \
  m.def(name, [](const py::object& x) { const Interval a = to_interval(x, name); return up([&] { return fn(a); }); }, py::arg("x"))
  SLIVER_UNARY("exp", exp);
  SLIVER_UNARY("log", log);
  SLIVER_UNARY("sin", sin);
  SLIVER_UNARY("cos", cos);
  SLIVER_UNARY("tan", tan);
  SLIVER_UNARY("atan", atan);
  SLIVER_UNARY("tanh", tanh);
  SLIVER_UNARY("sigmoid", sigmoid);
  SLIVER_UNARY("sqrt", sqrt);
  SLIVER_UNARY("sqr", sqr);
  SLIVER_UNARY("sign", sign);
#undef SLIVER_UNARY
  m.def("spow", [](const py::object& x, const py::object& a) {
    const Interval b = to_interval(x, "x"), e = to_interval(a, "a");
    return up([&] { return spow(b, e); });
  });

  m.def("_eval", [](const std::string& expression, const py::dict& boxes, const std::string& arith) {
    const app::Arithmetic mode = app::parse_arithmetic(arith);
    std::vector<app::Variable> vars;
    std::vector<std::string> names;
    for (const auto& [key, value] : boxes) {
      app::Variable v;
      v.name = key.cast<std::string>();
      v.range = to_range(v.name, value);
      vars.push_back(v);
      names.push_back(v.name);
    }
    const expr::Tape tape =
        expr::Tape::compile({expr::parse_expression(expression, names)}, static_cast<int>(names.size()));
    const app::Enclosures e = app::evaluate_enclosures(tape, vars, mode);
    return py::make_tuple(e.interval ? py::cast(*e.interval) : py::none(), e.affine ? py::cast(*e.affine) : py::none());
  });
  m.def("_verify", &verify_spec);
  m.def("_pave", &pave_spec);
  m.def("_builtin_spec_names", [] { return app::builtin_spec_names(); });
  m.def("_builtin_spec_text", [](const std::string& name) { return app::builtin_spec_text(name); });
  m.def("_lyap", &synth_lyap);
  m.def("_care", &synth_care);
  m.def("_dnn_riccati", &synth_dnn_riccati);
  m.def("_place", &synth_place);
  m.def("_robust_lyap", &synth_robust_lyap);
  m.def("_simulate", &simulate_scenario);
  m.def("_reproduce", &reproduce_experiment);
  m.def("_reproduce_names", [] { return runtime::reproduce_names(); });
}
