// Symbolic expressions: text -> hash-consed DAG -> exact derivatives (sound for nonsmooth functions).
//
// An Expr is an immutable handle to a node of a global hash-consed DAG: structurally equal
// subexpressions are one node, so `a == b` is pointer equality and common subexpressions are shared
// automatically (a Tape computes each node once). Nodes are freed when the last handle goes; creating
// and dropping expressions is thread safe.
// Constants keep their exact decimal text ("0.1" is 1/10, not a double): ConstantInfo carries the text,
// the tightest enclosing double interval and the nearest double; integers up to 2^53 are exact.
// Builders simplify only where the result is exactly equal where both sides are defined (0 + x = x,
// 1 * x = x, x * x = sqr(x), integer constant folding); no floating-point folding. A rewrite that drops
// an operand (0 * f = 0, f - f = 0, 0 / c = 0, f^0 = 1, ...) is made only when the dropped operand is
// total (defined at every point), so the result has the same domain as what was written: 0 * log(x)
// stays a product, empty where log(x) is undefined.
// Derivative rules of nonsmooth functions are sound for mean-value forms: for x, c in a box X,
// f(x) - f(c) lies in f'(X) (x - c) when f' is evaluated in interval arithmetic over X, because
// kinks use `select` (hull of both one-sided derivatives) and jumps use `jump` (the entire line).
// Grammar and semantics: docs/expressions.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <concepts>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "numerics/interval.hpp"

namespace sliver::expr {

// Parse and construction errors. what() is one line; parse errors start with "column N: " (1-based).
class ExpressionError : public std::runtime_error {
 public:
  explicit ExpressionError(const std::string& message, int column = 0);
  // 1-based column of the problem in the parsed text; 0 when it is not about a position.
  int column() const { return column_; }

 private:
  int column_;
};

// Node kinds. The order is part of no interface (do not persist the numbers).
enum class Op : std::uint8_t {
  constant,
  variable,
  neg,
  add,
  sub,
  mul,
  div,
  sqr,
  sqrt,
  exp,
  log,
  sin,
  cos,
  tan,
  atan,
  tanh,
  abs,
  sign,
  sigmoid,
  min,
  max,
  pow_int,  // x^n, n an int (Expr::exponent()); IEEE 1788 pown
  pow,      // x^y real power, defined for x > 0, or x = 0 and y > 0
  spow,     // |x|^a sign(x), a constant expression; spow(0, a) = 0
  // Internal ops produced by differentiation (also parseable, so to_string round-trips):
  select,   // select(c, p, n): p if c > 0, n if c < 0, hull of p and n when c may be 0
  jump,     // jump(u): 0 where u != 0, the entire line (-inf, inf) where u may be 0
  abs_pow,  // abs_pow(x, a) = |x|^a, a constant expression, with the limits at x = 0:
            // 0 for a > 0, 1 for a = 0, +inf for a < 0 (the derivative factor of spow)
};

// Name used in text ("sin", "+", "pow_int", ...).
const char* op_name(Op op);
// Number of Expr operands of an op (0 for constant/variable, 3 for select).
int op_arity(Op op);

// A numeric constant. text is canonical (trailing zeros dropped, integers as integers, "-" for
// negative values, "pi" / "-pi" for the built-in constant); parsing `text` gives the same constant.
struct ConstantInfo {
  std::string text;
  Interval enclosure;     // tightest double interval containing the exact value
  double nearest = 0.0;   // a double nearest to the exact value (inside enclosure)
  bool is_pi = false;     // the value is +pi or -pi (sign from `text`)
  bool is_integer = false;  // exact integer with |value| <= 2^53 (then enclosure is a point)
  std::int64_t integer = 0;  // the value when is_integer
};

namespace detail {
struct Node;
}

class Expr {
 public:
  // The constant 0.
  Expr();

  Op op() const;
  int num_args() const;
  // Operand i (0 <= i < num_args()).
  const Expr& arg(int i) const;

  bool is_constant() const { return op() == Op::constant; }
  bool is_variable() const { return op() == Op::variable; }
  // Precondition: is_constant(). References into the node: valid while an Expr holds it.
  const ConstantInfo& constant_info() const;
  // Precondition: is_variable().
  int variable_index() const;
  const std::string& variable_name() const;
  // Precondition: op() == Op::pow_int.
  int exponent() const;

  // Exact integer constants (|value| <= 2^53); nullopt for anything else.
  std::optional<std::int64_t> integer_value() const;
  bool is_zero() const;
  bool is_one() const;

  // Does the value depend on variable i (conservative above index 62: true if any such variable)?
  bool depends_on(int variable_index) const;
  // No variable anywhere below (a constant expression such as 7/9).
  bool is_constant_expression() const;
  // Defined at every point of every box: no division, log, sqrt, tan, real power, negative integer
  // power or abs_pow with exponent <= 0 whose argument is not a constant inside its domain.
  // Conservative: false means "may be undefined somewhere" (1/(x^2 + 1) is not total).
  bool is_total() const;
  // Largest variable index used, -1 if none.
  int max_variable_index() const;
  // Nodes in the DAG below and including this one (each shared node once), computed on demand.
  std::size_t dag_size() const;

  std::size_t hash() const;
  // Identity of the node (equal for equal expressions).
  const void* id() const { return node_.get(); }
  friend bool operator==(const Expr& a, const Expr& b) { return a.node_ == b.node_; }

  // Internal: expressions are made by the builders below.
  explicit Expr(std::shared_ptr<const detail::Node> node) : node_(std::move(node)) {}
  const detail::Node* node() const { return node_.get(); }

 private:
  std::shared_ptr<const detail::Node> node_;
};

namespace detail {

// A DAG node. Immutable after construction; owned through shared_ptr, interned in a global table.
struct Node : std::enable_shared_from_this<Node> {
  Op op = Op::constant;
  std::uint8_t num_args = 0;
  bool nonsmooth = false;      // sign/abs/min/max/select/jump/spow/abs_pow somewhere below
  bool discontinuous = false;  // sign/jump/select, or spow with an exponent not proved > 0, below
  bool total = true;           // defined everywhere (Expr::is_total)
  std::int32_t immediate = 0;  // pow_int exponent; variable index
  int max_variable = -1;
  std::uint64_t variable_mask = 0;  // bit i: depends on variable i (i < 63); bit 63: on some i >= 63
  std::size_t hash = 0;
  Expr args[3]{Expr(nullptr), Expr(nullptr), Expr(nullptr)};
  ConstantInfo constant;  // constants only
  std::string name;       // variables only
  bool interned = false;

  Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  ~Node();
};

}  // namespace detail

inline Op Expr::op() const { return node_->op; }
inline int Expr::num_args() const { return node_->num_args; }
inline const Expr& Expr::arg(int i) const { return node_->args[i]; }
inline const ConstantInfo& Expr::constant_info() const { return node_->constant; }
inline int Expr::variable_index() const { return node_->immediate; }
inline const std::string& Expr::variable_name() const { return node_->name; }
inline int Expr::exponent() const { return node_->immediate; }
inline std::size_t Expr::hash() const { return node_->hash; }
inline bool Expr::is_constant_expression() const { return node_->variable_mask == 0; }
inline bool Expr::is_total() const { return node_->total; }
inline int Expr::max_variable_index() const { return node_->max_variable; }
inline bool Expr::depends_on(int i) const {
  return i >= 0 && ((node_->variable_mask >> (i < 63 ? i : 63)) & 1u) != 0;
}

// ---- parsing -----------------------------------------------------------------------------------

// Parses `text` (grammar in docs/expressions.md). variables[i] becomes variable(i, variables[i]);
// constants maps names to decimal text, substituted as exact literals; `pi` is built in. Names are
// looked up as variable, then constant, then pi. Throws ExpressionError ("column N: ...").
Expr parse_expression(std::string_view text, const std::vector<std::string>& variables,
                      const std::map<std::string, std::string>& constants = {});

// True for the names the grammar itself defines (its functions and `pi`): a variable, parameter or
// constant of that name could never be referred to, so readers of specs refuse it.
bool is_reserved_name(std::string_view name);

// ---- builders (light, exact simplification) ---------------------------------------------------

// A decimal or hex-float literal ("0.1", "-2.5e-3", "0x1.8p+1"); throws ExpressionError if malformed.
Expr constant(std::string_view decimal_text);
Expr constant(const char* decimal_text);
Expr constant(const std::string& decimal_text);
// An exact integer; |value| must be <= 2^53 (else ExpressionError).
Expr constant(long integer);
template <std::integral I>
  requires(!std::same_as<I, long>)
Expr constant(I integer) {
  return constant(static_cast<long>(integer));
}
Expr pi_constant();
// Variable `index` (>= 0) called `name` (empty name: "x<index>").
Expr variable(int index, std::string name);

Expr operator-(const Expr& x);
inline Expr operator+(const Expr& x) { return x; }
Expr operator+(const Expr& a, const Expr& b);
Expr operator-(const Expr& a, const Expr& b);
Expr operator*(const Expr& a, const Expr& b);
Expr operator/(const Expr& a, const Expr& b);
// Integer operands are exact constants; floating-point operands are refused (write constant("0.1")).
template <std::integral I> Expr operator+(const Expr& a, I b) { return a + constant(static_cast<long>(b)); }
template <std::integral I> Expr operator+(I a, const Expr& b) { return constant(static_cast<long>(a)) + b; }
template <std::integral I> Expr operator-(const Expr& a, I b) { return a - constant(static_cast<long>(b)); }
template <std::integral I> Expr operator-(I a, const Expr& b) { return constant(static_cast<long>(a)) - b; }
template <std::integral I> Expr operator*(const Expr& a, I b) { return a * constant(static_cast<long>(b)); }
template <std::integral I> Expr operator*(I a, const Expr& b) { return constant(static_cast<long>(a)) * b; }
template <std::integral I> Expr operator/(const Expr& a, I b) { return a / constant(static_cast<long>(b)); }
template <std::integral I> Expr operator/(I a, const Expr& b) { return constant(static_cast<long>(a)) / b; }
template <std::floating_point F> Expr operator+(const Expr&, F) = delete;
template <std::floating_point F> Expr operator+(F, const Expr&) = delete;
template <std::floating_point F> Expr operator-(const Expr&, F) = delete;
template <std::floating_point F> Expr operator-(F, const Expr&) = delete;
template <std::floating_point F> Expr operator*(const Expr&, F) = delete;
template <std::floating_point F> Expr operator*(F, const Expr&) = delete;
template <std::floating_point F> Expr operator/(const Expr&, F) = delete;
template <std::floating_point F> Expr operator/(F, const Expr&) = delete;

Expr sqr(const Expr& x);
Expr sqrt(const Expr& x);
Expr exp(const Expr& x);
Expr log(const Expr& x);
Expr sin(const Expr& x);
Expr cos(const Expr& x);
Expr tan(const Expr& x);
Expr atan(const Expr& x);
Expr tanh(const Expr& x);
Expr abs(const Expr& x);
Expr sign(const Expr& x);
Expr sigmoid(const Expr& x);
Expr min(const Expr& a, const Expr& b);
Expr max(const Expr& a, const Expr& b);
Expr pow_int(const Expr& x, int n);
Expr pow(const Expr& x, const Expr& y);
// The exponent must be a constant expression (ExpressionError otherwise).
Expr spow(const Expr& x, const Expr& a);
Expr select(const Expr& c, const Expr& p, const Expr& n);
Expr jump(const Expr& u);
// The exponent must be a constant expression (ExpressionError otherwise).
Expr abs_pow(const Expr& x, const Expr& a);

// The generic builder: op applied to args (with the same simplification as the named builders).
// immediate is the exponent of pow_int. Not for constants and variables.
Expr apply(Op op, const Expr* args, int num_args, int immediate = 0);

// ---- analysis ----------------------------------------------------------------------------------

// Partial derivative with respect to variable `variable_index` (>= 0).
Expr differentiate(const Expr& e, int variable_index);
// [d e / d x_0, ..., d e / d x_{n-1}].
std::vector<Expr> gradient(const Expr& e, int n);
// H[i][j] = d^2 e / (d x_i d x_j), symmetric (computed for j >= i and mirrored).
std::vector<std::vector<Expr>> hessian(const Expr& e, int n);

// No sign, abs, min, max, select, jump, spow or abs_pow (spow/abs_pow are not smooth at 0).
bool is_smooth(const Expr& e);
// May be discontinuous on its domain: sign or jump present; also select (its branches may differ at
// c = 0) and spow with an exponent not proved > 0 (spow(x, 0) is sign(x)). Poles at domain
// boundaries (1/x, log, tan) are not counted: the function is undefined there.
bool has_discontinuity(const Expr& e);

// Text that parse_expression turns back into the same expression (same node), given the variable
// names used. Integer powers print as x^n, real powers as pow(x, y).
std::string to_string(const Expr& e);

// Every distinct node reachable from `roots`, children before parents (iterative: deep DAGs are fine).
std::vector<const detail::Node*> topological_order(const std::vector<Expr>& roots);

// Encloses the value of a constant expression (no variables) in interval arithmetic.
// Throws ExpressionError if e depends on a variable.
Interval constant_enclosure(const Expr& e);

}  // namespace sliver::expr

template <>
struct std::hash<sliver::expr::Expr> {
  std::size_t operator()(const sliver::expr::Expr& e) const noexcept { return e.hash(); }
};
