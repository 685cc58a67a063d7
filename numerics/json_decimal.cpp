#include "numerics/json_decimal.hpp"

#include <cmath>
#include <stdexcept>

#include "numerics/decimal.hpp"

namespace sliver {

namespace {

bool is_scalar(const Json& v) { return !v.is_array() && !v.is_object(); }

bool is_flat_array(const Json& v) {
  if (!v.is_array()) return false;
  for (const auto& item : v)
    if (!is_scalar(item)) return false;
  return true;
}

// Arrays of scalars, or arrays of arrays of scalars, print on one line.
bool prints_inline(const Json& v) {
  if (!v.is_array()) return false;
  for (const auto& item : v)
    if (!is_scalar(item) && !is_flat_array(item)) return false;
  return true;
}

void write(const Json& v, int indent, int depth, std::string& out) {
  const bool pretty = indent >= 0;
  const auto newline = [&](int d) {
    if (!pretty) return;
    out += '\n';
    out.append(static_cast<size_t>(indent * d), ' ');
  };
  if (v.is_object()) {
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      out += Json(it.key()).dump();
      out += pretty ? ": " : ":";
      write(it.value(), indent, depth + 1, out);
    }
    newline(depth);
    out += '}';
  } else if (v.is_array()) {
    if (v.empty()) {
      out += "[]";
      return;
    }
    // indent -1: compact; -2: on one line with ", " separators (inside a pretty document).
    const bool spaced = indent >= 0 || indent == -2;
    const bool inline_items = !pretty || prints_inline(v);
    out += '[';
    bool first = true;
    for (const auto& item : v) {
      if (!first) out += inline_items && spaced ? ", " : ",";
      first = false;
      if (!inline_items) newline(depth + 1);
      write(item, inline_items ? (spaced ? -2 : -1) : indent, depth + 1, out);
    }
    if (!inline_items) newline(depth);
    out += ']';
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    out += std::isfinite(d) ? format_double(d) : Json(format_double(d)).dump();
  } else {
    out += v.dump();
  }
}

}  // namespace

IntervalMatrix json_to_interval_matrix(const Json& value, const std::string& what) {
  if (is_scalar(value)) {
    IntervalMatrix m(1, 1);
    m(0, 0) = json_enclosure(value, what);
    return m;
  }
  if (!value.is_array() || value.empty() || !value.front().is_array())
    throw std::invalid_argument(what + ": expected a matrix [[..], ..] (a list of rows)");
  const auto rows = static_cast<Eigen::Index>(value.size());
  const auto cols = static_cast<Eigen::Index>(value.front().size());
  if (cols == 0) throw std::invalid_argument(what + ": rows must not be empty");
  IntervalMatrix m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Json& row = value[static_cast<size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      throw std::invalid_argument(what + ": row " + std::to_string(i) + " does not have " + std::to_string(cols) +
                                  " entries");
    for (Eigen::Index j = 0; j < cols; ++j)
      m(i, j) = json_enclosure(row[static_cast<size_t>(j)],
                               what + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
  }
  return m;
}

IntervalVector json_to_interval_vector(const Json& value, const std::string& what) {
  if (is_scalar(value)) {
    IntervalVector v(1);
    v(0) = json_enclosure(value, what);
    return v;
  }
  if (!value.is_array() || value.empty()) throw std::invalid_argument(what + ": expected a list of numbers");
  IntervalVector v(static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = json_enclosure(value[i], what + "[" + std::to_string(i) + "]");
  return v;
}

Json json_from_double(double v) {
  if (std::isnan(v)) return "nan";
  if (v == kInf) return "inf";
  if (v == -kInf) return "-inf";
  return v == 0 ? 0.0 : v;
}

Json json_from_interval(const Interval& x) {
  if (is_empty(x)) return Json::array({"nan", "nan"});
  return Json::array({json_from_double(x.lower()), json_from_double(x.upper())});
}

Json json_from_matrix(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(json_from_double(m(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json json_from_interval_matrix(const IntervalMatrix& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(json_from_interval(m(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string dump_json(const Json& value, int indent) {
  std::string out;
  write(value, indent, 0, out);
  return out;
}

}  // namespace sliver
