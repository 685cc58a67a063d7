#include "synthesis/structural.hpp"

#include <algorithm>
#include <functional>
#include <vector>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"
#include "synthesis/lyapunov.hpp"

namespace sliver {

namespace {

using Eigen::Index;
using Indices = std::vector<Index>;

bool is_zero(const Interval& x) { return x.lower() == 0.0 && x.upper() == 0.0; }
bool is_point(const Interval& x) { return x.lower() == x.upper(); }

// Strongly connected components of the graph with an edge j -> i where A(i, j) may be nonzero
// (Tarjan), each with its states in increasing order.
std::vector<Indices> components(const IntervalMatrix& a, const Indices& states) {
  const Index n = static_cast<Index>(states.size());
  std::vector<Index> index(n, -1), low(n, 0);
  std::vector<bool> on_stack(n, false);
  Indices stack;
  std::vector<Indices> out;
  Index counter = 0;
  std::function<void(Index)> visit = [&](Index v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (Index w = 0; w < n; ++w) {
      if (w == v || is_zero(a(states[w], states[v]))) continue;
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      Indices c;
      Index w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        c.push_back(states[w]);
      } while (w != v);
      std::sort(c.begin(), c.end());
      out.push_back(std::move(c));
    }
  };
  for (Index v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  return out;
}

Indices all_states(Index n) {
  Indices s(n);
  for (Index i = 0; i < n; ++i) s[i] = i;
  return s;
}

IntervalMatrix block(const IntervalMatrix& a, const Indices& rows, const Indices& cols) {
  IntervalMatrix b(rows.size(), cols.size());
  for (size_t j = 0; j < cols.size(); ++j)
    for (size_t i = 0; i < rows.size(); ++i) b(i, j) = a(rows[i], cols[j]);
  return b;
}

std::string state_list(const Indices& s) {
  std::string out;
  for (size_t k = 0; k < s.size() && k < 8; ++k) out += (k ? ", x" : "x") + std::to_string(s[k] + 1);
  if (s.size() > 8) out += ", ...";
  return out;
}

// Why the square block b has an eigenvalue with Re >= 0, if that is proved.
std::optional<std::string> block_not_hurwitz(const IntervalMatrix& b) {
  Interval trace(0.0);
  {
    UpwardRounding up;
    for (Index i = 0; i < b.rows(); ++i) trace += b(i, i);
  }
  // The trace is the sum of the eigenvalues: if all had Re < 0 it would be negative.
  if (trace.lower() >= 0.0) return "its trace is >= " + format_double(trace.lower());
  if (prove_hurwitz(b) == Certainty::refuted)
    return std::string("A^T P + P A < 0 with P not positive definite (inertia theorem)");
  return std::nullopt;
}

// States reachable from `sources` along edges j -> i where A(i, j) may be nonzero (forward) or
// i -> j (backward: the states whose value can influence a source).
std::vector<bool> closure(const IntervalMatrix& a, std::vector<bool> marked, bool forward) {
  const Index n = a.rows();
  Indices work;
  for (Index i = 0; i < n; ++i)
    if (marked[i]) work.push_back(i);
  while (!work.empty()) {
    const Index v = work.back();
    work.pop_back();
    for (Index w = 0; w < n; ++w) {
      if (marked[w] || is_zero(forward ? a(w, v) : a(v, w))) continue;
      marked[w] = true;
      work.push_back(w);
    }
  }
  return marked;
}

bool exactly_negative_transpose(const IntervalMatrix& a, const Indices& p, const Indices& q) {
  if (p.size() != q.size()) return false;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < p.size(); ++j) {
      const Interval& x = a(q[i], q[j]);
      const Interval& y = a(p[j], p[i]);
      if (!is_point(x) || !is_point(y) || x.lower() != -y.lower()) return false;
    }
  return true;
}

// A 2x2 point block with exactly zero trace: its eigenvalues sum to 0 (they are mu and -mu).
bool zero_trace_pair(const IntervalMatrix& a, const Indices& c) {
  if (c.size() != 2) return false;
  const Interval& p = a(c[0], c[0]);
  const Interval& q = a(c[1], c[1]);
  return is_point(p) && is_point(q) && p.lower() == -q.lower();
}

// ... and with a determinant proved > 0 its eigenvalues are +-i sqrt(det), on the imaginary axis.
bool imaginary_pair(const IntervalMatrix& a, const Indices& c) {
  if (!zero_trace_pair(a, c)) return false;
  UpwardRounding up;
  const Interval det = a(c[0], c[0]) * a(c[1], c[1]) - a(c[0], c[1]) * a(c[1], c[0]);
  return det.lower() > 0.0;
}

}  // namespace

std::optional<std::string> prove_not_hurwitz(const IntervalMatrix& A) {
  if (A.rows() != A.cols() || A.rows() == 0) return std::nullopt;
  for (const Indices& c : components(A, all_states(A.rows()))) {
    const auto why = block_not_hurwitz(block(A, c, c));
    if (why) return "the block of " + state_list(c) + " has an eigenvalue with Re >= 0: " + *why;
  }
  return std::nullopt;
}

std::optional<std::string> prove_not_stabilizable(const IntervalMatrix& A, const IntervalMatrix& B) {
  const Index n = A.rows();
  if (A.cols() != n || B.rows() != n) return std::nullopt;
  std::vector<bool> reached(n, false);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < B.cols(); ++k)
      if (!is_zero(B(i, k))) reached[i] = true;
  reached = closure(A, reached, true);
  Indices unreached;
  for (Index i = 0; i < n; ++i)
    if (!reached[i]) unreached.push_back(i);
  if (unreached.empty()) return std::nullopt;
  for (const Indices& c : components(A, unreached)) {
    const auto why = block_not_hurwitz(block(A, c, c));
    if (why)
      return "(A, B) is not stabilizable: no input reaches " + state_list(c) +
             " (exact zeros of A and B), and their block of A has an eigenvalue with Re >= 0 (" + *why + ")";
  }
  return std::nullopt;
}

std::optional<std::string> prove_imaginary_hamiltonian_mode(const IntervalMatrix& A, const IntervalMatrix& Q) {
  const Index n = A.rows();
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) return std::nullopt;
  std::vector<bool> seen(n, false);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < n; ++k)
      if (!is_zero(Q(i, k)) || !is_zero(Q(k, i))) seen[i] = true;
  seen = closure(A, seen, false);
  Indices unseen;
  for (Index i = 0; i < n; ++i)
    if (!seen[i]) unseen.push_back(i);
  if (unseen.empty()) return std::nullopt;
  for (const Indices& c : components(A, unseen)) {
    if (exactly_negative_transpose(A, c, c))
      return "the Hamiltonian has eigenvalues on the imaginary axis: the block of " + state_list(c) +
             " of A is exactly skew-symmetric (imaginary eigenvalues) and invisible to Q (exact zeros of A and Q)";
    if (imaginary_pair(A, c))
      return "the Hamiltonian has eigenvalues on the imaginary axis: the 2x2 block of " + state_list(c) +
             " of A has trace exactly 0 and a positive determinant (eigenvalues +-i sqrt(det)) and is invisible "
             "to Q (exact zeros of A and Q)";
  }
  return std::nullopt;
}

std::optional<std::string> prove_lyapunov_singular(const IntervalMatrix& A) {
  if (A.rows() != A.cols() || A.rows() == 0) return std::nullopt;
  const auto cs = components(A, all_states(A.rows()));
  for (const Indices& c : cs)
    if (zero_trace_pair(A, c))
      return "no unique solution: the 2x2 diagonal block of " + state_list(c) +
             " of A (exact zeros elsewhere) has trace exactly 0, so its eigenvalues satisfy lambda_1 + lambda_2 = 0";
  for (size_t i = 0; i < cs.size(); ++i)
    for (size_t j = i; j < cs.size(); ++j)
      if (exactly_negative_transpose(A, cs[i], cs[j]))
        return "no unique solution: the diagonal blocks of " + state_list(cs[i]) + " and " + state_list(cs[j]) +
               " of A (exact zeros elsewhere) satisfy A_jj = -A_ii^T, so eigenvalues lambda_i + lambda_j = 0";
  return std::nullopt;
}

}  // namespace sliver
