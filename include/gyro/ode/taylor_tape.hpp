#pragma once
/// @file
/// The decomposition step of Taylor's method (Jorba & Zou 2005, TIDES; Biscani & Izzo 2021, heyoka): a model's
/// `rhs`, written once and templated on Scalar, is run once with the recording scalar `taylor::Record<T>`, which
/// builds an expression DAG of elementary operations instead of computing numbers:
///   - common subexpressions are shared (hash-consing: an operation on the same operands is one node);
///   - operations on constants only are folded while recording, in T, so what the model's constructor computes
///     from its parameters (cos φ, κ = a − sin φ, 1/P) is a constant, not a node;
///   - a constant factor is pulled out of products and quotients, (c u) v = c (u v), so that products that
///     differ only by constants share one node.
/// Constants are never merged by value: the DAG's structure (its signature) is the same for every parameter
/// set, so one generated kernel (taylor_codegen.hpp) serves every parameter set, the values being read from the
/// tape recorded at run time (taylor.hpp). Models call sin, cos, exp unqualified (with `using std::sin` ...)
/// so that argument-dependent lookup finds the overloads below.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "gyro/ode/model.hpp"

namespace gyro::taylor {

/// The elementary operations. `_c` forms take a constant operand b; `c_sub` is c − u, `c_div` is c / u.
enum class Op : std::uint8_t { constant, time, state, add, sub, mul, square, div, add_c, c_sub, mul_c, c_div, sin, cos, exp };

/// One node: its operation and operands (node indices; for sin and cos, b is the partner node).
struct Node {
  Op op;
  int a = -1;
  int b = -1;
};

/// The recorded DAG: nodes in topological (creation) order, the values of the constant nodes, and the outputs
/// (the state derivatives, then the event functions).
template <class T>
class Tape {
 public:
  std::vector<Node> nodes;
  std::vector<T> values;  ///< per node: the constant's value (0 for the others)
  std::vector<int> outputs;
  int state_count = 0;
  int event_count = 0;

  int constant(T v) { return push({Op::constant}, v); }
  int time() { return intern(Op::time, -1, -1); }
  int state(int i) {
    if (i != state_count) throw std::logic_error("taylor::Tape: the state variables are recorded in order");
    ++state_count;
    return push({Op::state, i}, T(0));
  }
  bool is_constant(int n) const { return nodes[static_cast<std::size_t>(n)].op == Op::constant; }
  T value(int n) const { return values[static_cast<std::size_t>(n)]; }
  const Node& node(int n) const { return nodes[static_cast<std::size_t>(n)]; }

  /// A node u·c with c a constant: returns (u, c) for mul_c, (u, -1) otherwise.
  std::pair<int, int> split_scale(int n) const {
    const Node& d = node(n);
    return d.op == Op::mul_c ? std::pair{d.a, d.b} : std::pair{n, -1};
  }

  int binary(Op op, int a, int b) {
    using std::exp;
    const bool ca = is_constant(a), cb = is_constant(b);
    if (ca && cb) {
      const T x = value(a), y = value(b);
      switch (op) {
        case Op::add: return constant(x + y);
        case Op::sub: return constant(x - y);
        case Op::mul: return constant(x * y);
        default: return constant(x / y);
      }
    }
    switch (op) {
      case Op::add:
        if (ca) return add_c(b, a);
        if (cb) return add_c(a, b);
        return intern(Op::add, std::min(a, b), std::max(a, b));
      case Op::sub:
        if (ca) return intern(Op::c_sub, b, a);
        if (cb) return add_c(a, constant(-value(b)));
        return intern(Op::sub, a, b);
      case Op::mul: {
        if (ca) return mul_c(b, a);
        if (cb) return mul_c(a, b);
        const auto [u, su] = split_scale(a);
        const auto [v, sv] = split_scale(b);
        int r = u == v ? intern(Op::square, u, u) : intern(Op::mul, std::min(u, v), std::max(u, v));
        if (su >= 0) r = mul_c(r, su);
        if (sv >= 0) r = mul_c(r, sv);
        return r;
      }
      default: {  // div
        if (cb) return mul_c(a, constant(T(1) / value(b)));
        if (ca) return intern(Op::c_div, b, a);
        const auto [u, su] = split_scale(a);
        const auto [v, sv] = split_scale(b);
        int r = intern(Op::div, u, v);
        if (su >= 0) r = mul_c(r, su);
        if (sv >= 0) r = mul_c(r, constant(T(1) / value(sv)));
        return r;
      }
    }
  }
  /// sin u and cos u are one pair of nodes (their recurrences need each other).
  int sin_cos(int u, bool want_sin) {
    using std::cos;
    using std::sin;
    if (is_constant(u)) return constant(want_sin ? sin(value(u)) : cos(value(u)));
    const auto key = std::tuple{Op::sin, u, -1};
    auto it = memo_.find(key);
    int s;
    if (it == memo_.end()) {
      s = push({Op::sin, u, -1}, T(0));
      const int c = push({Op::cos, u, s}, T(0));
      nodes[static_cast<std::size_t>(s)].b = c;
      memo_[key] = s;
    } else {
      s = it->second;
    }
    return want_sin ? s : node(s).b;
  }
  int exp_of(int u) {
    using std::exp;
    if (is_constant(u)) return constant(exp(value(u)));
    return intern(Op::exp, u, -1);
  }

  /// Per node: 1 where the outputs depend on it (a constant operand included; a sin or cos keeps its partner).
  std::vector<char> live() const {
    std::vector<char> on(nodes.size(), 0);
    std::vector<int> work(outputs.begin(), outputs.end());
    while (!work.empty()) {
      const auto n = static_cast<std::size_t>(work.back());
      work.pop_back();
      if (on[n]) continue;
      on[n] = 1;
      const Node& d = nodes[n];
      if (d.op == Op::constant || d.op == Op::state || d.op == Op::time) continue;
      if (d.a >= 0) work.push_back(d.a);
      if (d.b >= 0) work.push_back(d.b);
    }
    return on;
  }

  /// The signature of the structure (FNV-1a over the nodes and outputs): equal tapes of one model, whatever
  /// its parameter values.
  std::uint64_t signature() const {
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&](std::int64_t v) {
      for (int i = 0; i < 8; ++i) {
        h ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xffu;
        h *= 1099511628211ull;
      }
    };
    mix(state_count), mix(event_count);
    for (const Node& n : nodes) mix(static_cast<int>(n.op)), mix(n.a), mix(n.b);
    for (int o : outputs) mix(o);
    return h;
  }

  /// The tape that Record operations write to (one per thread, set by Recording).
  static Tape*& active() {
    thread_local Tape* tape = nullptr;
    return tape;
  }

 private:
  int push(Node n, T v) {
    nodes.push_back(n);
    values.push_back(v);
    return static_cast<int>(nodes.size()) - 1;
  }
  int intern(Op op, int a, int b) {
    const auto key = std::tuple{op, a, b};
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    const int n = push({op, a, b}, T(0));
    memo_[key] = n;
    return n;
  }
  int add_c(int u, int c) {
    if (node(u).op == Op::add_c) return intern(Op::add_c, node(u).a, constant(value(node(u).b) + value(c)));
    return intern(Op::add_c, u, c);
  }
  int mul_c(int u, int c) {
    if (node(u).op == Op::mul_c) return intern(Op::mul_c, node(u).a, constant(value(node(u).b) * value(c)));
    return intern(Op::mul_c, u, c);
  }
  std::map<std::tuple<Op, int, int>, int> memo_;
};

/// The factoring pass (run by record() on every tape): the same function with fewer series products, each of
/// which costs a convolution (~k multiplications at order k) where a sum or a constant factor costs one:
///   - a sum is flattened through its single-use sums and constant factors into terms c_i · m_i, and a single-use
///     product m_i into its factors; the factor shared by the most terms is taken out of them (a·b + a·c·d →
///     a·(b + c·d)), greedily and again inside, as Horner's scheme does for a polynomial in many variables;
///   - a single-use reciprocal c / v among a product's factors becomes one quotient: u · (c / v) → c · (u / v).
/// Nodes used more than once stay as they are (their sharing is kept). Every decision looks at the structure
/// only, never at a constant's value, so the factored tape's structure (its signature) is still the same for
/// every parameter set; the new constants (products and sums of the old) are computed in T.
template <class T>
class Factoring {
 public:
  explicit Factoring(const Tape<T>& in) : in_(in), uses_(in.nodes.size(), 0), map_(in.nodes.size(), -1) {
    for (int o : in.outputs) ++uses_[idx(o)];
    const std::vector<char> live = in.live();
    for (int n = 0; n < static_cast<int>(in.nodes.size()); ++n)
      if (live[idx(n)])
        for (int m : operands(n)) ++uses_[idx(m)];
  }

  Tape<T> run() {
    for (int n = 0; n < static_cast<int>(in_.nodes.size()); ++n) {
      if (in_.node(n).op == Op::state) map_[idx(n)] = out_.state(in_.node(n).a);
      if (in_.node(n).op == Op::time) map_[idx(n)] = out_.time();
    }
    for (int o : in_.outputs) out_.outputs.push_back(emit(o));
    out_.event_count = in_.event_count;
    return std::move(out_);
  }

 private:
  /// A coefficient: sign · k, or sign alone (a structural ±1) when !scaled.
  struct Coef {
    bool scaled = false;
    T k = T(1);
    int sign = 1;
    Coef times(const Coef& o) const { return {scaled || o.scaled, k * o.k, sign * o.sign}; }
    T value() const { return T(sign) * k; }
  };
  /// c · Π factors; a factor is a node of the input (>= 0) or a sum already written to the output (−1 − its id
  /// there).
  struct Term {
    Coef c;
    std::vector<int> factors;  // sorted; empty: the constant c
  };

  static std::size_t idx(int n) { return static_cast<std::size_t>(n); }
  static bool is_linear(Op op) {
    return op == Op::add || op == Op::sub || op == Op::add_c || op == Op::c_sub || op == Op::mul_c;
  }
  /// The operands n uses (a constant operand of a `_c` form is a value, not a use).
  std::vector<int> operands(int n) const {
    const Node& d = in_.node(n);
    switch (d.op) {
      case Op::constant:
      case Op::state:
      case Op::time: return {};
      case Op::add:
      case Op::sub:
      case Op::mul:
      case Op::div: return {d.a, d.b};
      default: return {d.a};  // square (a == b), the `_c` forms, sin, cos, exp
    }
  }
  bool single(int n) const { return uses_[idx(n)] == 1; }

  /// n's factors: a single-use product is opened, anything else is one factor.
  void factors_of(int n, std::vector<int>& f) const {
    const Node& d = in_.node(n);
    if ((d.op == Op::mul || d.op == Op::square) && single(n)) {
      factors_of(d.a, f), factors_of(d.b, f);
    } else {
      f.push_back(n);
    }
  }
  /// n as terms (a sum opened through its single-use sums), each scaled by c.
  void terms_of(int n, const Coef& c, std::vector<Term>& terms, T& constant, bool& has_constant) const {
    const Node& d = in_.node(n);
    const auto open = [&](int m, const Coef& cm) {
      if (is_linear(in_.node(m).op) && single(m))
        terms_of(m, cm, terms, constant, has_constant);
      else
        terms.push_back(term(m, cm));
    };
    switch (d.op) {
      case Op::add: open(d.a, c), open(d.b, c); break;
      case Op::sub: open(d.a, c), open(d.b, c.times({false, T(1), -1})); break;
      case Op::add_c:
        open(d.a, c);
        constant += c.value() * in_.value(d.b), has_constant = true;
        break;
      case Op::c_sub:
        constant += c.value() * in_.value(d.b), has_constant = true;
        open(d.a, c.times({false, T(1), -1}));
        break;
      case Op::mul_c: open(d.a, c.times({true, in_.value(d.b), 1})); break;
      default: terms.push_back(term(n, c)); break;
    }
  }
  Term term(int n, const Coef& c) const {
    Term t{c, {}};
    factors_of(n, t.factors);
    std::sort(t.factors.begin(), t.factors.end());
    return t;
  }

  int emit(int n) {
    if (map_[idx(n)] >= 0) return map_[idx(n)];
    const Node& d = in_.node(n);
    int r;
    switch (d.op) {
      case Op::constant: r = out_.constant(in_.value(n)); break;
      case Op::mul:
      case Op::square: {  // opened whatever its own uses
        std::vector<int> f;
        factors_of(d.a, f), factors_of(d.b, f);
        std::sort(f.begin(), f.end());
        r = product(f);
        break;
      }
      case Op::div: r = out_.binary(Op::div, emit(d.a), emit(d.b)); break;
      case Op::c_div: r = out_.binary(Op::div, out_.constant(in_.value(d.b)), emit(d.a)); break;
      case Op::sin:
      case Op::cos: r = out_.sin_cos(emit(d.a), d.op == Op::sin); break;
      case Op::exp: r = out_.exp_of(emit(d.a)); break;
      default: {  // a sum
        std::vector<Term> terms;
        T constant = T(0);
        bool has_constant = false;
        terms_of(n, {}, terms, constant, has_constant);
        r = sum(std::move(terms), constant, has_constant);
      }
    }
    map_[idx(n)] = r;
    return r;
  }
  int factor(int f) { return f >= 0 ? emit(f) : -1 - f; }

  /// The product of factors (sorted), a single-use reciprocal c / v among them fused: c · (rest / v).
  int product(const std::vector<int>& f) {
    auto recip = f.end();
    if (f.size() > 1)
      recip = std::find_if(f.begin(), f.end(), [&](int x) { return x >= 0 && in_.node(x).op == Op::c_div && single(x); });
    int r = -1;
    for (auto it = f.begin(); it != f.end(); ++it)
      if (it != recip) r = r < 0 ? factor(*it) : out_.binary(Op::mul, r, factor(*it));
    if (recip != f.end()) {
      const Node& d = in_.node(*recip);
      r = out_.binary(Op::mul, out_.binary(Op::div, r, emit(d.a)), out_.constant(in_.value(d.b)));
    }
    return r;
  }

  /// Σ c_i · Π factors_i (+ constant), the most shared factor taken out first.
  int sum(std::vector<Term> terms, T constant, bool has_constant) {
    std::vector<std::pair<int, int>> parts;  // (output node, sign), in order
    while (!terms.empty()) {
      std::map<int, int> count;
      for (const Term& t : terms) {
        std::vector<int> u = t.factors;
        u.erase(std::unique(u.begin(), u.end()), u.end());
        for (int x : u) ++count[x];
      }
      int best = 0, best_count = 1;
      for (const auto& [x, c] : count)
        if (c > best_count) best = x, best_count = c;
      if (best_count < 2) break;
      std::vector<Term> inner, rest;
      T inner_constant = T(0);
      bool inner_has_constant = false;
      for (Term& t : terms) {
        const auto it = std::find(t.factors.begin(), t.factors.end(), best);
        if (it == t.factors.end()) {
          rest.push_back(std::move(t));
          continue;
        }
        t.factors.erase(it);
        if (t.factors.empty())
          inner_constant += t.c.value(), inner_has_constant = true;
        else
          inner.push_back(std::move(t));
      }
      const int in_sum = sum(std::move(inner), inner_constant, inner_has_constant);
      std::vector<int> f{best, -1 - in_sum};
      std::sort(f.begin(), f.end());
      parts.emplace_back(product(f), 1);
      terms = std::move(rest);
    }
    for (const Term& t : terms) {
      if (t.factors.empty()) {
        constant += t.c.value(), has_constant = true;
        continue;
      }
      int r = product(t.factors);
      if (t.c.scaled) r = out_.binary(Op::mul, r, out_.constant(t.c.value()));
      parts.emplace_back(r, t.c.scaled ? 1 : t.c.sign);
    }
    // a positive part first (a sum of negative parts only starts from the constant, or from 0)
    std::stable_partition(parts.begin(), parts.end(), [](const auto& p) { return p.second > 0; });
    if (parts.empty()) return out_.constant(constant);
    int acc;
    if (parts.front().second > 0) {
      acc = parts.front().first;
    } else {
      acc = out_.binary(Op::sub, out_.constant(has_constant ? constant : T(0)), parts.front().first);
      has_constant = false;
    }
    for (std::size_t i = 1; i < parts.size(); ++i)
      acc = out_.binary(parts[i].second > 0 ? Op::add : Op::sub, acc, parts[i].first);
    return has_constant ? out_.binary(Op::add, acc, out_.constant(constant)) : acc;
  }

  const Tape<T>& in_;
  std::vector<int> uses_, map_;
  Tape<T> out_;
};

/// The recording scalar: a node of the active tape. Arithmetic values convert to constants.
template <class T>
class Record {
 public:
  Record() = default;
  template <class U>
    requires std::is_arithmetic_v<U>
  Record(U v) : id_(tape().constant(T(v))) {}  // NOLINT: implicit, as a double literal converts to double
  static Record node(int id) {
    Record r;
    r.id_ = id;
    return r;
  }
  int id() const {
    if (id_ < 0) throw std::logic_error("taylor::Record: an unset value was used (a component the rhs did not write)");
    return id_;
  }
  static Tape<T>& tape() {
    Tape<T>* t = Tape<T>::active();
    if (!t) throw std::logic_error("taylor::Record used outside a taylor::Recording");
    return *t;
  }

  friend Record operator+(const Record& a, const Record& b) { return node(tape().binary(Op::add, a.id(), b.id())); }
  friend Record operator-(const Record& a, const Record& b) { return node(tape().binary(Op::sub, a.id(), b.id())); }
  friend Record operator*(const Record& a, const Record& b) { return node(tape().binary(Op::mul, a.id(), b.id())); }
  friend Record operator/(const Record& a, const Record& b) { return node(tape().binary(Op::div, a.id(), b.id())); }
  friend Record operator-(const Record& a) { return Record(-1) * a; }
  friend Record operator+(const Record& a) { return a; }
  Record& operator+=(const Record& b) { return *this = *this + b; }
  Record& operator-=(const Record& b) { return *this = *this - b; }
  Record& operator*=(const Record& b) { return *this = *this * b; }
  Record& operator/=(const Record& b) { return *this = *this / b; }
  friend Record sin(const Record& u) { return node(tape().sin_cos(u.id(), true)); }
  friend Record cos(const Record& u) { return node(tape().sin_cos(u.id(), false)); }
  friend Record exp(const Record& u) { return node(tape().exp_of(u.id())); }

 private:
  int id_ = -1;
};

/// Records `model`'s right-hand side (and event functions) into a tape: the model is rebuilt with the recording
/// scalar through its `cast<NewScalar>()`, so its constructor's arithmetic on the parameters is folded in T.
/// The tape is then factored (Factoring), unless `factor` is false (the tests compare the two).
template <class T, class M>
Tape<T> record(const M& model, bool factor = true) {
  using R = Record<T>;
  Tape<T> tape;
  struct Scope {
    Tape<T>*& slot;
    Tape<T>* saved;
    ~Scope() { slot = saved; }
  } scope{Tape<T>::active(), Tape<T>::active()};
  Tape<T>::active() = &tape;
  const auto rm = model.template cast<R>();
  using RM = std::decay_t<decltype(rm)>;
  typename RM::State x, dx;
  for (int i = 0; i < RM::kStateSize; ++i) x[i] = R::node(tape.state(i));
  const R t = R::node(tape.time());
  rm.rhs(t, x, dx);
  for (int i = 0; i < RM::kStateSize; ++i) tape.outputs.push_back(dx[i].id());
  if constexpr (HasEvents<M>) {
    Eigen::Matrix<R, event_count<M>(), 1> g;
    rm.events(t, x, g);
    for (int i = 0; i < event_count<M>(); ++i) tape.outputs.push_back(g[i].id());
    tape.event_count = event_count<M>();
  }
  return factor ? Factoring<T>(tape).run() : tape;
}

}  // namespace gyro::taylor

namespace gyro {
template <class T>
inline constexpr bool kIsRecordingScalar<taylor::Record<T>> = true;
}  // namespace gyro

template <class T>
struct Eigen::NumTraits<gyro::taylor::Record<T>> : Eigen::NumTraits<T> {
  using Real = gyro::taylor::Record<T>;
  using NonInteger = gyro::taylor::Record<T>;
  using Nested = gyro::taylor::Record<T>;
  using Literal = gyro::taylor::Record<T>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 1, AddCost = 1, MulCost = 1 };
};
