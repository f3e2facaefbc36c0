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
template <class T, class M>
Tape<T> record(const M& model) {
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
  return tape;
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
