// Expression DAG: interning, builders with exact simplification, derivatives, printing.
#include "numerics/expression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "numerics/expression_internal.hpp"
#include "numerics/rounding.hpp"
#include "numerics/tape.hpp"

namespace sliver::expr {

ExpressionError::ExpressionError(const std::string& message, int column)
    : std::runtime_error(message), column_(column) {}

const char* op_name(Op op) {
  switch (op) {
    case Op::constant: return "constant";
    case Op::variable: return "variable";
    case Op::neg: return "neg";
    case Op::add: return "+";
    case Op::sub: return "-";
    case Op::mul: return "*";
    case Op::div: return "/";
    case Op::sqr: return "sqr";
    case Op::sqrt: return "sqrt";
    case Op::exp: return "exp";
    case Op::log: return "log";
    case Op::sin: return "sin";
    case Op::cos: return "cos";
    case Op::tan: return "tan";
    case Op::atan: return "atan";
    case Op::tanh: return "tanh";
    case Op::abs: return "abs";
    case Op::sign: return "sign";
    case Op::sigmoid: return "sigmoid";
    case Op::min: return "min";
    case Op::max: return "max";
    case Op::pow_int: return "pow_int";
    case Op::pow: return "pow";
    case Op::spow: return "spow";
    case Op::select: return "select";
    case Op::jump: return "jump";
    case Op::abs_pow: return "abs_pow";
  }
  return "?";
}

int op_arity(Op op) {
  switch (op) {
    case Op::constant:
    case Op::variable: return 0;
    case Op::add:
    case Op::sub:
    case Op::mul:
    case Op::div:
    case Op::min:
    case Op::max:
    case Op::pow:
    case Op::spow:
    case Op::abs_pow: return 2;
    case Op::select: return 3;
    default: return 1;
  }
}

// ---- interning ---------------------------------------------------------------------------------

namespace detail {
namespace {

// What identifies a node: op, immediate, operand nodes, and the text of a constant / name of a variable.
struct Key {
  Op op;
  std::int32_t immediate;
  const Node* args[3];
  std::string_view text;
  std::size_t hash;
};

std::size_t mix(std::size_t h, std::size_t v) {
  // 64-bit hash combine (from splitmix64's finalizer); deterministic across runs.
  v += 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  v ^= v >> 30;
  v *= 0xbf58476d1ce4e5b9ULL;
  v ^= v >> 27;
  return h ^ v;
}

void finish_hash(Key& k) {
  std::size_t h = mix(static_cast<std::size_t>(k.op), static_cast<std::size_t>(static_cast<std::uint32_t>(k.immediate)));
  for (const Node* a : k.args) h = mix(h, a ? a->hash : 0x51ed270b27a7b5ULL);
  if (!k.text.empty()) h = mix(h, std::hash<std::string_view>{}(k.text));
  k.hash = h;
}

bool matches(const Node& n, const Key& k) {
  if (n.op != k.op || n.immediate != k.immediate) return false;
  for (int i = 0; i < 3; ++i)
    if (n.args[i].node() != k.args[i]) return false;
  if (k.op == Op::constant) return n.constant.text == k.text;
  if (k.op == Op::variable) return n.name == k.text;
  return true;
}

// The table is sharded so that threads building expressions rarely wait on each other. It is never
// destroyed: expressions held in static objects may die after it would have been.
// Each shard is an open-addressing table of (hash, node) with tombstones; nodes remove themselves
// when they die.
struct Shard {
  static inline Node* const kTombstone = reinterpret_cast<Node*>(std::uintptr_t{1});
  struct Entry {
    std::size_t hash = 0;
    Node* node = nullptr;
  };
  std::mutex mutex;
  std::vector<Entry> entries = std::vector<Entry>(64);
  std::size_t live = 0;
  std::size_t used = 0;  // live + tombstones

  std::size_t mask() const { return entries.size() - 1; }
  static std::size_t start(std::size_t hash) { return (hash >> 7) ^ hash; }

  template <class Match>
  Node* find(std::size_t hash, Match&& match) {
    for (std::size_t i = start(hash) & mask();; i = (i + 1) & mask()) {
      const Entry& e = entries[i];
      if (!e.node) return nullptr;
      if (e.node != kTombstone && e.hash == hash && match(*e.node)) return e.node;
    }
  }
  void insert(std::size_t hash, Node* node) {
    if ((used + 1) * 4 > entries.size() * 3) rebuild();
    for (std::size_t i = start(hash) & mask();; i = (i + 1) & mask()) {
      Entry& e = entries[i];
      if (!e.node || e.node == kTombstone) {
        if (!e.node) ++used;
        e = Entry{hash, node};
        ++live;
        return;
      }
    }
  }
  void erase(std::size_t hash, const Node* node) {
    for (std::size_t i = start(hash) & mask();; i = (i + 1) & mask()) {
      Entry& e = entries[i];
      if (!e.node) return;
      if (e.node == node) {
        e.node = kTombstone;
        --live;
        return;
      }
    }
  }
  void rebuild() {
    std::size_t size = 64;
    while (size < (live + 1) * 3) size *= 2;  // load <= 1/3 after a rebuild
    std::vector<Entry> old = std::move(entries);
    entries.assign(size, Entry{});
    used = live = 0;
    for (const Entry& e : old)
      if (e.node && e.node != kTombstone) insert(e.hash, e.node);
  }
};
constexpr std::size_t kShards = 64;

Shard& shard_for(std::size_t hash) {
  static Shard* const shards = new Shard[kShards];
  return shards[(hash ^ (hash >> 29)) % kShards];
}

std::shared_ptr<const Node> find_locked(Shard& s, const Key& k) {
  // An expired match is a node being destroyed right now (it removes itself under this lock); a
  // fresh node replaces it, so keep looking past it.
  // Careful: nothing here may drop a strong reference while the shard is locked (the last one would
  // run ~Node, which locks the shard again). weak_from_this() is called on the non-const node on
  // purpose: converting weak_ptr<Node> to weak_ptr<const Node> takes (and drops) a temporary strong
  // reference inside libstdc++.
  std::shared_ptr<const Node> found;
  s.find(k.hash, [&](Node& n) {
    if (!matches(n, k)) return false;
    std::weak_ptr<Node> weak = n.weak_from_this();
    found = weak.lock();  // never the last owner: found outlives the lock (moved to the caller)
    return found != nullptr;
  });
  return found;
}

bool spow_exponent_positive(const Expr& a);

// Is the operation of n defined for every value its (total) operands can take? Only constant
// arguments are judged; anything else that may leave the domain counts as partial.
bool operation_total(const Node& n) {
  auto constant_where = [&](int i, auto&& ok) {
    const Expr& a = n.args[i];
    return a.is_constant() && ok(a.constant_info().enclosure);
  };
  auto nonzero = [](const Interval& c) { return !zero_in(c); };
  switch (n.op) {
    case Op::div: return constant_where(1, nonzero);
    case Op::sqrt: return constant_where(0, [](const Interval& c) { return c.lower() >= 0; });
    case Op::log: return constant_where(0, [](const Interval& c) { return c.lower() > 0; });
    // A decimal constant is rational, never an odd multiple of pi/2; pi is no pole either.
    case Op::tan: return n.args[0].is_constant();
    case Op::pow_int: return n.immediate >= 0 || constant_where(0, nonzero);
    case Op::pow: return constant_where(0, [](const Interval& c) { return c.lower() > 0; });
    case Op::abs_pow: return spow_exponent_positive(n.args[1]) || constant_where(0, nonzero);
    default: return true;
  }
}

// Finds the node for k, or makes it: fill(node) sets the payload (constant info / name).
template <class Fill>
Expr intern(const Key& k, const Expr* args, Fill&& fill) {
  Shard& s = shard_for(k.hash);
  {
    std::lock_guard lock(s.mutex);
    if (auto p = find_locked(s, k)) return Expr(std::move(p));
  }
  auto node = std::make_shared<Node>();
  node->op = k.op;
  node->immediate = k.immediate;
  node->hash = k.hash;
  const int n = op_arity(k.op);
  node->num_args = static_cast<std::uint8_t>(n);
  for (int i = 0; i < n; ++i) {
    const Node& a = *args[i].node();
    node->args[i] = args[i];
    node->nonsmooth = node->nonsmooth || a.nonsmooth;
    node->discontinuous = node->discontinuous || a.discontinuous;
    node->total = node->total && a.total;
    node->variable_mask |= a.variable_mask;
    node->max_variable = std::max(node->max_variable, a.max_variable);
  }
  switch (k.op) {
    case Op::abs:
    case Op::min:
    case Op::max:
    case Op::abs_pow: node->nonsmooth = true; break;
    case Op::sign:
    case Op::select:
    case Op::jump:
      node->nonsmooth = true;
      node->discontinuous = true;
      break;
    case Op::spow:
      node->nonsmooth = true;
      if (!spow_exponent_positive(node->args[1])) node->discontinuous = true;
      break;
    case Op::variable:
      node->variable_mask = std::uint64_t{1} << std::min(k.immediate, 63);
      node->max_variable = k.immediate;
      break;
    default: break;
  }
  if (node->total) node->total = operation_total(*node);
  fill(*node);
  std::lock_guard lock(s.mutex);
  if (auto p = find_locked(s, k)) return Expr(std::move(p));  // another thread was faster
  node->interned = true;
  s.insert(k.hash, node.get());
  return Expr(std::shared_ptr<const Node>(std::move(node)));
}

Key make_key(Op op, const Expr* args, int n, std::int32_t immediate, std::string_view text = {}) {
  Key k{op, immediate, {nullptr, nullptr, nullptr}, text, 0};
  for (int i = 0; i < n; ++i) k.args[i] = args[i].node();
  finish_hash(k);
  return k;
}

Expr make(Op op, const Expr* args, int n, std::int32_t immediate = 0) {
  return intern(make_key(op, args, n, immediate), args, [](Node&) {});
}
Expr make(Op op, const Expr& a) { return make(op, &a, 1); }
Expr make(Op op, const Expr& a, const Expr& b) {
  const Expr args[2] = {a, b};
  return make(op, args, 2);
}

// Destroying a long chain of nodes recursively would overflow the stack; past a depth, operands are
// parked here and released iteratively by the outermost destructor on this thread.
thread_local int destroy_depth = 0;
thread_local std::vector<Expr>* parked = nullptr;

}  // namespace

Node::~Node() {
  if (interned) {
    Shard& s = shard_for(hash);
    std::lock_guard lock(s.mutex);
    s.erase(hash, this);
  }
  if (num_args == 0) return;
  if (destroy_depth > 200) {
    if (!parked) parked = new std::vector<Expr>();  // per thread, kept for the thread's lifetime
    for (int i = 0; i < num_args; ++i) parked->push_back(std::move(args[i]));
    return;
  }
  ++destroy_depth;
  for (int i = 0; i < num_args; ++i) args[i] = Expr(nullptr);
  if (destroy_depth == 1 && parked) {
    while (!parked->empty()) {
      Expr e = std::move(parked->back());
      parked->pop_back();
    }
  }
  --destroy_depth;
}

Expr intern_constant(std::string_view text, InfoMaker make_info) {
  const Key k = make_key(Op::constant, nullptr, 0, 0, text);
  return intern(k, nullptr, [&](Node& n) { n.constant = make_info(); });
}

const Expr& zero_constant() {
  static const Expr z = integer_constant(0);
  return z;
}

Expr integer_constant(std::int64_t value) {
  const std::string text = std::to_string(value);
  return intern_constant(text, [&] {
    ConstantInfo c;
    c.text = text;
    c.enclosure = Interval(static_cast<double>(value));
    c.nearest = static_cast<double>(value);
    c.is_integer = true;
    c.integer = value;
    return c;
  });
}

Expr negated_constant(const Expr& e) {
  const ConstantInfo& c = e.constant_info();
  if (c.is_integer) return integer_constant(-c.integer);
  const std::string text = c.text[0] == '-' ? c.text.substr(1) : "-" + c.text;
  return intern_constant(text, [&] {
    ConstantInfo n = c;
    n.text = text;
    n.enclosure = Interval(-c.enclosure.upper(), -c.enclosure.lower(), true);
    n.nearest = -c.nearest;
    return n;
  });
}

namespace {

bool spow_exponent_positive(const Expr& a) {
  if (a.is_constant()) return a.constant_info().enclosure.lower() > 0;
  if (!a.is_constant_expression()) return false;
  const Interval e = constant_enclosure(a);
  return !is_empty(e) && e.lower() > 0;
}

}  // namespace
}  // namespace detail

Expr::Expr() : Expr(detail::zero_constant()) {}

std::optional<std::int64_t> Expr::integer_value() const {
  if (node_->op == Op::constant && node_->constant.is_integer) return node_->constant.integer;
  return std::nullopt;
}
bool Expr::is_zero() const { return node_->op == Op::constant && node_->constant.is_integer && node_->constant.integer == 0; }
bool Expr::is_one() const { return node_->op == Op::constant && node_->constant.is_integer && node_->constant.integer == 1; }

std::size_t Expr::dag_size() const { return topological_order({*this}).size(); }

// ---- builders ----------------------------------------------------------------------------------

using detail::integer_constant;
using detail::make;
using detail::negated_constant;

namespace {

const Expr& zero() { return detail::zero_constant(); }
const Expr& one() {
  static const Expr o = integer_constant(1);
  return o;
}

bool is_int(const Expr& e, std::int64_t& v) {
  if (e.op() != Op::constant || !e.constant_info().is_integer) return false;
  v = e.constant_info().integer;
  return true;
}
bool is_int_value(const Expr& e, std::int64_t v) {
  std::int64_t w;
  return is_int(e, w) && w == v;
}
bool negative_constant(const Expr& e) { return e.is_constant() && e.constant_info().text[0] == '-'; }

// An exact integer result if it is small enough to stay exact, else nullopt (no folding then).
// Operands are at most 2^53 in magnitude, so sums never overflow; products are checked.
std::optional<Expr> exact(std::int64_t v) {
  if (v > detail::kMaxExactInteger || v < -detail::kMaxExactInteger) return std::nullopt;
  return integer_constant(v);
}
std::optional<Expr> exact_product(std::int64_t u, std::int64_t v) {
  std::int64_t r;
  if (__builtin_mul_overflow(u, v, &r)) return std::nullopt;
  return exact(r);
}

}  // namespace

Expr constant(long integer) {
  if (integer > detail::kMaxExactInteger || integer < -detail::kMaxExactInteger)
    throw ExpressionError("integer constant " + std::to_string(integer) + " is not exact in double (|n| > 2^53)");
  return integer_constant(integer);
}

Expr pi_constant() {
  return detail::intern_constant("pi", [] {
    ConstantInfo c;
    c.text = "pi";
    c.enclosure = pi_interval();
    c.nearest = 3.141592653589793;
    c.is_pi = true;
    return c;
  });
}

Expr variable(int index, std::string name) {
  if (index < 0) throw ExpressionError("variable index must be >= 0, got " + std::to_string(index));
  if (name.empty()) name = "x" + std::to_string(index);
  const detail::Key k = detail::make_key(Op::variable, nullptr, 0, index, name);
  return detail::intern(k, nullptr, [&](detail::Node& n) { n.name = name; });
}

Expr operator-(const Expr& x) {
  if (x.is_constant()) return negated_constant(x);
  if (x.op() == Op::neg) return x.arg(0);
  if (x.op() == Op::sub) return x.arg(1) - x.arg(0);
  if (x.op() == Op::mul && x.arg(0).is_constant()) return negated_constant(x.arg(0)) * x.arg(1);
  return make(Op::neg, x);
}

Expr operator+(const Expr& a, const Expr& b) {
  if (a.is_zero()) return b;
  if (b.is_zero()) return a;
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v))
    if (auto r = exact(u + v)) return *r;
  if (b.op() == Op::neg) return a - b.arg(0);
  if (a.op() == Op::neg) return b - a.arg(0);
  if (negative_constant(b)) return a - negated_constant(b);
  if (negative_constant(a)) return b - negated_constant(a);
  return make(Op::add, a, b);
}

Expr operator-(const Expr& a, const Expr& b) {
  if (b.is_zero()) return a;
  if (a.is_zero()) return -b;
  if (a == b && a.is_total()) return zero();
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v))
    if (auto r = exact(u - v)) return *r;
  if (b.op() == Op::neg) return a + b.arg(0);
  if (negative_constant(b)) return a + negated_constant(b);
  return make(Op::sub, a, b);
}

Expr operator*(const Expr& a, const Expr& b) {
  if ((a.is_zero() && b.is_total()) || (b.is_zero() && a.is_total())) return zero();
  if (a.is_one()) return b;
  if (b.is_one()) return a;
  if (is_int_value(a, -1)) return -b;
  if (is_int_value(b, -1)) return -a;
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v))
    if (auto r = exact_product(u, v)) return *r;
  if (b.is_constant() && !a.is_constant()) return b * a;  // constants first: "2*x"
  if (is_int(a, u) && b.op() == Op::mul && is_int(b.arg(0), v))
    if (auto r = exact_product(u, v)) return *r * b.arg(1);
  if (a == b) return sqr(a);
  if (a.op() == Op::neg) return -(a.arg(0) * b);
  if (b.op() == Op::neg) return -(a * b.arg(0));
  return make(Op::mul, a, b);
}

Expr operator/(const Expr& a, const Expr& b) {
  if (b.is_one()) return a;
  if (is_int_value(b, -1)) return -a;
  // 0/b = 0 only where b != 0: kept unless b is a nonzero constant (0/0 and 0/x stay quotients).
  if (a.is_zero() && b.is_constant() && !zero_in(b.constant_info().enclosure)) return zero();
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v) && v != 0 && u % v == 0) return integer_constant(u / v);
  if (a.op() == Op::neg) return -(a.arg(0) / b);
  if (b.op() == Op::neg) return -(a / b.arg(0));
  return make(Op::div, a, b);
}

Expr sqr(const Expr& x) {
  std::int64_t u;
  if (is_int(x, u))
    if (auto r = exact_product(u, u)) return *r;
  if (x.op() == Op::neg || x.op() == Op::abs) return sqr(x.arg(0));
  return make(Op::sqr, x);
}

Expr sqrt(const Expr& x) {
  if (x.is_zero() || x.is_one()) return x;
  return make(Op::sqrt, x);
}

Expr exp(const Expr& x) { return x.is_zero() ? one() : make(Op::exp, x); }
Expr log(const Expr& x) { return x.is_one() ? zero() : make(Op::log, x); }
Expr sin(const Expr& x) { return x.is_zero() ? zero() : make(Op::sin, x); }
Expr cos(const Expr& x) { return x.is_zero() ? one() : make(Op::cos, x); }
Expr tan(const Expr& x) { return x.is_zero() ? zero() : make(Op::tan, x); }
Expr atan(const Expr& x) { return x.is_zero() ? zero() : make(Op::atan, x); }
Expr tanh(const Expr& x) { return x.is_zero() ? zero() : make(Op::tanh, x); }
Expr sigmoid(const Expr& x) { return x.is_zero() ? constant("0.5") : make(Op::sigmoid, x); }

Expr abs(const Expr& x) {
  if (x.is_constant()) return negative_constant(x) ? negated_constant(x) : x;
  if (x.op() == Op::abs || x.op() == Op::sqr) return x;
  if (x.op() == Op::neg) return abs(x.arg(0));
  return make(Op::abs, x);
}

Expr sign(const Expr& x) {
  if (x.is_constant()) {
    const Interval& e = x.constant_info().enclosure;
    return integer_constant(e.lower() > 0 ? 1 : (e.upper() < 0 ? -1 : 0));
  }
  if (x.op() == Op::sign) return x;
  return make(Op::sign, x);
}

Expr min(const Expr& a, const Expr& b) {
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v)) return integer_constant(std::min(u, v));
  if (a == b) return a;
  return make(Op::min, a, b);
}

Expr max(const Expr& a, const Expr& b) {
  std::int64_t u, v;
  if (is_int(a, u) && is_int(b, v)) return integer_constant(std::max(u, v));
  if (a == b) return a;
  return make(Op::max, a, b);
}

Expr pow_int(const Expr& x, int n) {
  if (n == 0 && x.is_total()) return one();  // x^0 = 1 wherever x is defined (docs/expressions.md)
  if (n == 1) return x;
  if (n == 2) return sqr(x);
  if (x.is_one()) return x;
  if (x.is_zero() && n > 0) return x;
  std::int64_t u;
  if (is_int(x, u) && n > 0 && n < 64) {
    std::int64_t r = 1;
    bool fits = true;
    for (int i = 0; i < n && fits; ++i) {
      fits = !__builtin_mul_overflow(r, u, &r) && r <= detail::kMaxExactInteger && r >= -detail::kMaxExactInteger;
    }
    if (fits) return integer_constant(r);
  }
  return make(Op::pow_int, &x, 1, n);
}

Expr pow(const Expr& x, const Expr& y) { return make(Op::pow, x, y); }

Expr spow(const Expr& x, const Expr& a) {
  if (!a.is_constant_expression()) throw ExpressionError("the exponent of 'spow' must be a constant expression");
  if (a.is_one()) return x;
  if (a.is_zero()) return sign(x);
  return make(Op::spow, x, a);
}

Expr select(const Expr& c, const Expr& p, const Expr& n) {
  if (p == n && c.is_total()) return p;
  if (c.is_constant()) {
    const Interval& e = c.constant_info().enclosure;
    if (e.lower() > 0) return p;
    if (e.upper() < 0) return n;
  }
  const Expr args[3] = {c, p, n};
  return make(Op::select, args, 3);
}

Expr jump(const Expr& u) {
  if (u.is_constant() && !zero_in(u.constant_info().enclosure)) return zero();
  return make(Op::jump, u);
}

Expr abs_pow(const Expr& x, const Expr& a) {
  std::int64_t k;
  if (is_int(a, k) && k >= 0 && k <= std::numeric_limits<int>::max()) {
    if (k == 0 && x.is_total()) return one();
    if (k == 0) return make(Op::abs_pow, x, a);
    if (k == 1) return abs(x);
    return pow_int(k % 2 == 0 ? x : abs(x), static_cast<int>(k));
  }
  return make(Op::abs_pow, x, a);
}

Expr apply(Op op, const Expr* a, int n, int immediate) {
  if (n != op_arity(op) || op == Op::constant || op == Op::variable)
    throw ExpressionError(std::string("apply: '") + op_name(op) + "' cannot be built from " + std::to_string(n) + " operands");
  switch (op) {
    case Op::neg: return -a[0];
    case Op::add: return a[0] + a[1];
    case Op::sub: return a[0] - a[1];
    case Op::mul: return a[0] * a[1];
    case Op::div: return a[0] / a[1];
    case Op::sqr: return sqr(a[0]);
    case Op::sqrt: return sqrt(a[0]);
    case Op::exp: return exp(a[0]);
    case Op::log: return log(a[0]);
    case Op::sin: return sin(a[0]);
    case Op::cos: return cos(a[0]);
    case Op::tan: return tan(a[0]);
    case Op::atan: return atan(a[0]);
    case Op::tanh: return tanh(a[0]);
    case Op::abs: return abs(a[0]);
    case Op::sign: return sign(a[0]);
    case Op::sigmoid: return sigmoid(a[0]);
    case Op::min: return min(a[0], a[1]);
    case Op::max: return max(a[0], a[1]);
    case Op::pow_int: return pow_int(a[0], immediate);
    case Op::pow: return pow(a[0], a[1]);
    case Op::spow: return spow(a[0], a[1]);
    case Op::select: return select(a[0], a[1], a[2]);
    case Op::jump: return jump(a[0]);
    case Op::abs_pow: return abs_pow(a[0], a[1]);
    case Op::constant:
    case Op::variable: break;
  }
  throw ExpressionError("apply: unknown op");
}

// ---- traversal ---------------------------------------------------------------------------------

namespace detail {

std::size_t NodeIndex::bucket(const Node* node) const {
  const auto p = reinterpret_cast<std::uintptr_t>(node);
  return static_cast<std::size_t>((p >> 4) * 0x9e3779b97f4a7c15ULL >> 20) & (table_.size() - 1);
}

void NodeIndex::clear() {
  for (std::uint32_t b : used_) table_[b].first = nullptr;
  used_.clear();
}

std::uint32_t* NodeIndex::find(const Node* node) {
  if (table_.empty()) return nullptr;
  for (std::size_t i = bucket(node);; i = (i + 1) & (table_.size() - 1)) {
    if (table_[i].first == node) return &table_[i].second;
    if (!table_[i].first) return nullptr;
  }
}

std::pair<std::uint32_t*, bool> NodeIndex::insert(const Node* node, std::uint32_t value) {
  if ((used_.size() + 1) * 2 > table_.size()) grow();
  for (std::size_t i = bucket(node);; i = (i + 1) & (table_.size() - 1)) {
    if (table_[i].first == node) return {&table_[i].second, false};
    if (!table_[i].first) {
      table_[i] = {node, value};
      used_.push_back(static_cast<std::uint32_t>(i));
      return {&table_[i].second, true};
    }
  }
}

void NodeIndex::grow() {
  std::vector<std::pair<const Node*, std::uint32_t>> old;
  old.reserve(used_.size());
  for (std::uint32_t b : used_) old.push_back(table_[b]);
  table_.assign(std::max<std::size_t>(64, table_.size() * 2), {nullptr, 0});
  used_.clear();
  for (const auto& [n, v] : old) insert(n, v);
}

void topological_order(const std::vector<Expr>& roots, std::vector<const Node*>& order, NodeIndex& index) {
  order.clear();
  index.clear();
  constexpr std::uint32_t kOpen = 0xffffffffu;  // on the stack, not yet ordered
  thread_local std::vector<std::pair<const Node*, int>> stack;
  for (const Expr& r : roots) {
    if (!index.insert(r.node(), kOpen).second) continue;
    stack.emplace_back(r.node(), 0);
    while (!stack.empty()) {
      auto& [n, i] = stack.back();
      if (i < n->num_args) {
        const Node* child = n->args[i++].node();
        if (index.insert(child, kOpen).second) stack.emplace_back(child, 0);
      } else {
        *index.find(n) = static_cast<std::uint32_t>(order.size());
        order.push_back(n);
        stack.pop_back();
      }
    }
  }
}

}  // namespace detail

std::vector<const detail::Node*> topological_order(const std::vector<Expr>& roots) {
  std::vector<const detail::Node*> order;
  thread_local detail::NodeIndex index;
  detail::topological_order(roots, order, index);
  return order;
}

Interval constant_enclosure(const Expr& e) {
  if (e.is_constant()) return e.constant_info().enclosure;
  if (!e.is_constant_expression())
    throw ExpressionError("not a constant expression: '" + to_string(e) + "'");
  const Tape tape = Tape::compile({e}, 0);
  UpwardRounding up;
  Interval result;
  Workspace<Interval> ws;
  tape.evaluate<Interval>(nullptr, &result, ws);
  return result;
}

bool is_smooth(const Expr& e) { return !e.node()->nonsmooth; }
bool has_discontinuity(const Expr& e) { return e.node()->discontinuous; }

// ---- derivatives -------------------------------------------------------------------------------

namespace {

// d e / d x_var for node e, given the derivatives d(i) of its operands.
template <class D>
Expr derivative_rule(const Expr& e, D&& d) {
  const Op op = e.op();
  const Expr& u = e.arg(0);
  switch (op) {
    case Op::constant: return zero();
    case Op::variable: return zero();  // the variable itself is handled by the caller
    case Op::neg: return -d(0);
    case Op::add: return d(0) + d(1);
    case Op::sub: return d(0) - d(1);
    // A derivative is meaningful only where e is defined, so a product with the zero derivative of
    // an operand that does not depend on the variable is dropped even when the other factor is
    // partial (the domain of e is guarded by its callers, not by its derivative).
    case Op::mul:
      if (d(0).is_zero()) return u * d(1);
      if (d(1).is_zero()) return d(0) * e.arg(1);
      return d(0) * e.arg(1) + u * d(1);
    case Op::div: {
      const Expr& v = e.arg(1);
      if (d(1).is_zero()) return d(0) / v;
      if (d(0).is_zero()) return -(u * d(1)) / sqr(v);
      return (d(0) * v - u * d(1)) / sqr(v);
    }
    case Op::sqr: return 2 * u * d(0);
    case Op::sqrt: return d(0) / (2 * e);
    case Op::exp: return e * d(0);
    case Op::log: return d(0) / u;
    case Op::sin: return cos(u) * d(0);
    case Op::cos: return -(sin(u) * d(0));
    case Op::tan: return (1 + sqr(e)) * d(0);
    case Op::atan: return d(0) / (1 + sqr(u));
    case Op::tanh: return (1 - sqr(e)) * d(0);
    case Op::abs: return select(u, d(0), -d(0));
    // sign jumps at u = 0: jump(u) is the entire line there, so a mean-value form over the jump is
    // never tighter than the jump itself.
    case Op::sign: return jump(u) * d(0);
    case Op::sigmoid: return e * (1 - e) * d(0);
    // Kinks: at a = b the hull of both one-sided derivatives (Clarke's generalised gradient).
    case Op::min: return select(e.arg(1) - u, d(0), d(1));
    case Op::max: return select(u - e.arg(1), d(0), d(1));
    case Op::pow_int: return e.exponent() * pow_int(u, e.exponent() - 1) * d(0);
    case Op::pow: {
      const Expr& y = e.arg(1);
      // abs_pow gives the one-sided limits at u = 0 (+inf for y < 1) where pow(0, y - 1) is undefined.
      if (d(1).is_zero()) return y * abs_pow(u, y - 1) * d(0);
      if (d(0).is_zero()) return e * log(u) * d(1);
      return e * (d(1) * log(u) + y * d(0) / u);
    }
    case Op::spow: {
      const Expr& a = e.arg(1);
      Expr r = a * abs_pow(u, a - 1) * d(0);
      // spow(u, a) with a <= 0 jumps at u = 0 (a = 0 is sign(u)).
      if (!detail::spow_exponent_positive(a)) r = r + jump(u) * d(0);
      return r;
    }
    case Op::select: {
      const Expr& c = e.arg(0);
      Expr r = select(c, d(1), d(2));
      // Where the branches differ at c = 0, select jumps by (p - n) as c crosses 0.
      if (!(e.arg(1) == e.arg(2)) && !d(0).is_zero()) r = r + jump(c) * (e.arg(1) - e.arg(2)) * d(0);
      return r;
    }
    case Op::jump: return jump(u) * d(0);
    case Op::abs_pow: {
      const Expr& a = e.arg(1);
      Expr r = a * abs_pow(u, a - 1) * select(u, d(0), -d(0));
      if (!d(1).is_zero()) r = r + e * log(abs(u)) * d(1);
      return r;
    }
  }
  return zero();
}

}  // namespace

Expr differentiate(const Expr& e, int var) {
  if (var < 0) throw ExpressionError("differentiate: variable index must be >= 0, got " + std::to_string(var));
  if (!e.depends_on(var)) return zero();
  // Nodes that depend on var, children first; every other node has derivative 0.
  std::unordered_map<const detail::Node*, Expr> derivative;
  std::vector<std::pair<Expr, int>> stack;
  stack.emplace_back(e, 0);
  derivative.emplace(e.node(), Expr(nullptr));
  while (!stack.empty()) {
    auto& top = stack.back();
    const Expr node = top.first;
    if (top.second < node.num_args()) {
      const Expr& child = node.arg(top.second++);
      if (child.depends_on(var) && derivative.emplace(child.node(), Expr(nullptr)).second) stack.emplace_back(child, 0);
      continue;
    }
    stack.pop_back();
    Expr d;
    if (node.is_variable()) {
      d = node.variable_index() == var ? one() : zero();
    } else {
      Expr operand_derivative[3];
      for (int i = 0; i < node.num_args(); ++i) {
        const Expr& c = node.arg(i);
        if (c.depends_on(var)) operand_derivative[i] = derivative.at(c.node());
      }
      d = derivative_rule(node, [&](int i) -> const Expr& { return operand_derivative[i]; });
    }
    derivative[node.node()] = std::move(d);
  }
  return derivative.at(e.node());
}

std::vector<Expr> gradient(const Expr& e, int n) {
  std::vector<Expr> g;
  g.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) g.push_back(differentiate(e, i));
  return g;
}

std::vector<std::vector<Expr>> hessian(const Expr& e, int n) {
  const std::vector<Expr> g = gradient(e, n);
  std::vector<std::vector<Expr>> h(static_cast<std::size_t>(std::max(n, 0)), std::vector<Expr>(static_cast<std::size_t>(std::max(n, 0))));
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) h[i][j] = h[j][i] = differentiate(g[i], j);
  return h;
}

// ---- printing ----------------------------------------------------------------------------------

namespace {

// Binding strength in the grammar: 1 sum, 2 product, 3 unary minus, 4 power, 5 atom / call.
int level(const detail::Node* n) {
  switch (n->op) {
    case Op::constant: return n->constant.text[0] == '-' ? 3 : 5;
    case Op::add:
    case Op::sub: return 1;
    case Op::mul:
    case Op::div: return 2;
    case Op::neg: return 3;
    case Op::pow_int: return 4;
    default: return 5;
  }
}

}  // namespace

std::string to_string(const Expr& root) {
  std::string out;
  // Explicit stack of pending output: either a node (printed with parentheses if it binds weaker
  // than min_level) or a fixed piece of text. Iterative, so deep expressions print fine.
  struct Item {
    const detail::Node* node;  // a node to print, or
    const char* text;          // a fixed piece of text, or (both null) the integer `value`
    int value;                 // node: the weakest binding printed without parentheses
  };
  std::vector<Item> stack{{root.node(), nullptr, 0}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (!item.node) {
      if (item.text) {
        out += item.text;
      } else {
        out += std::to_string(item.value);
      }
      continue;
    }
    const detail::Node* n = item.node;
    const bool paren = level(n) < item.value;
    if (n->op == Op::constant || n->op == Op::variable) {
      if (paren) out += '(';
      out += n->op == Op::constant ? n->constant.text : n->name;
      if (paren) out += ')';
      continue;
    }
    // Pushed in reverse order of printing.
    auto child = [&](int i, int min_level) { stack.push_back({n->args[i].node(), nullptr, min_level}); };
    auto text = [&](const char* t) { stack.push_back({nullptr, t, 0}); };
    if (paren) text(")");
    switch (n->op) {
      case Op::add:
      case Op::sub:
        child(1, 2);  // a + (b + c) is another tree than (a + b) + c
        text(n->op == Op::add ? " + " : " - ");
        child(0, 1);
        break;
      case Op::mul:
      case Op::div:
        child(1, 3);
        text(n->op == Op::mul ? "*" : "/");
        child(0, 2);
        break;
      case Op::neg:
        child(0, 4);
        text("-");
        break;
      case Op::pow_int:
        stack.push_back({nullptr, nullptr, n->immediate});
        text("^");
        child(0, 5);
        break;
      default:
        text(")");
        for (int i = n->num_args - 1; i >= 0; --i) {
          child(i, 0);
          if (i > 0) text(", ");
        }
        text("(");
        text(op_name(n->op));
        break;
    }
    if (paren) text("(");
  }
  return out;
}

}  // namespace sliver::expr
