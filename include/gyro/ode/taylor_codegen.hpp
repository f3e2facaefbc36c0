#pragma once
/// @file
/// The build-time half of the Taylor driver: emits, for a model recorded once (taylor_tape.hpp), C++ source of
/// a `TaylorKernel<Model>` specialisation whose `series` computes the Taylor coefficients of the state to a
/// given order as straight-line code over the DAG: one statement per node and order, no dispatch on the
/// operation at run time. The parameters stay run-time values: every constant is read from an array the
/// driver fills from a tape recorded with the model's own values (the kernel only fixes the structure, which
/// `kSignature` identifies). A generator program (tools/taylor_generate.cpp) writes these into the build tree.

#include <ostream>
#include <string>
#include <vector>

#include "gyro/ode/taylor_tape.hpp"

namespace gyro::taylor {

/// The highest order whose double kernel is emitted unrolled (Jorba–Zou's order at ε = 1e-18 is 22; a run-time
/// loop over the orders serves beyond, and long double).
inline constexpr int kMaxUnrolledOrder = 22;

/// Writes `template <class S> struct TaylorKernel<model_template<S>> { ... };` for `model` (any Scalar) to os.
/// `model_template` is the model's class template as the generated file names it (e.g. "gyro::CardanGyro").
template <class M>
void emit_kernel(std::ostream& os, const std::string& model_template, const M& model) {
  const Tape<double> tape = record<double>(model);
  const int n_nodes = static_cast<int>(tape.nodes.size());
  const int N = tape.state_count;
  const std::vector<char> live = tape.live();  // the nodes the outputs depend on
  // rows: the state (0..N−1), time (N), then the live operation nodes; constants index c[]
  std::vector<int> row(static_cast<std::size_t>(n_nodes), -1), cidx(static_cast<std::size_t>(n_nodes), -1);
  int rows = N + 1, consts = 0;
  for (int n = 0; n < n_nodes; ++n) {
    const Node& d = tape.node(n);
    const auto i = static_cast<std::size_t>(n);
    if (d.op == Op::constant)
      cidx[i] = consts++;
    else if (d.op == Op::state)
      row[i] = d.a;
    else if (d.op == Op::time)
      row[i] = N;
    else if (live[i])
      row[i] = rows++;
  }
  // the unrolled kernels' convolutions are dot products of contiguous rows: the second operand of each is also
  // stored in reverse (rev: w[rev][31 − k] = w[row][k]), and the argument of sin, cos and exp as j·u_j (du)
  const auto sz = static_cast<std::size_t>(n_nodes);
  std::vector<int> rev(sz, -1), du(sz, -1), reversed_operand(sz, -1);
  int fixed_rows = rows;
  const auto need_rev = [&](int n) {
    if (rev[static_cast<std::size_t>(n)] < 0) rev[static_cast<std::size_t>(n)] = fixed_rows++;
  };
  const auto need_du = [&](int n) {
    if (du[static_cast<std::size_t>(n)] < 0) du[static_cast<std::size_t>(n)] = fixed_rows++;
  };
  for (int n = 0; n < n_nodes; ++n) {
    const Node& d = tape.node(n);
    if (row[static_cast<std::size_t>(n)] < 0) continue;
    switch (d.op) {
      case Op::mul: {
        const int r = rev[static_cast<std::size_t>(d.a)] >= 0 && rev[static_cast<std::size_t>(d.b)] < 0 ? d.a : d.b;
        need_rev(r);
        reversed_operand[static_cast<std::size_t>(n)] = r;
        break;
      }
      case Op::square: need_rev(d.a); break;
      case Op::div:
      case Op::c_div: need_rev(n); break;
      case Op::sin: need_du(d.a), need_rev(n), need_rev(d.b); break;
      case Op::exp: need_du(d.a), need_rev(n); break;
      default: break;
    }
  }
  // transient nodes: read only at their own order (by sums, constant multiples, a quotient's numerator, the state
  // update), so the unrolled kernels keep them in locals and never store their rows (the rows stay, for nodes_at)
  std::vector<char> transient(sz, 0);
  for (int n = 0; n < n_nodes; ++n) {
    const auto i = static_cast<std::size_t>(n);
    const Op op = tape.node(n).op;
    transient[i] = row[i] >= 0 && rev[i] < 0 && du[i] < 0 && op != Op::state && op != Op::time && op != Op::sin &&
                   op != Op::cos;
  }
  for (int n = 0; n < n_nodes; ++n) {
    const Node& d = tape.node(n);
    if (row[static_cast<std::size_t>(n)] < 0) continue;
    const auto keep = [&](int m) { transient[static_cast<std::size_t>(m)] = 0; };
    switch (d.op) {
      case Op::mul: keep(d.a), keep(d.b); break;
      case Op::square:
      case Op::c_div: keep(d.a); break;
      case Op::div: keep(d.b); break;
      default: break;
    }
  }
  for (int e = 0; e < tape.event_count; ++e) transient[static_cast<std::size_t>(tape.outputs[static_cast<std::size_t>(N + e)])] = 0;
  const auto W = [&](int n) { return "w[" + std::to_string(row[static_cast<std::size_t>(n)]) + "]"; };
  const auto WR = [&](int n) { return "w[" + std::to_string(rev[static_cast<std::size_t>(n)]) + "]"; };
  const auto WD = [&](int n) { return "w[" + std::to_string(du[static_cast<std::size_t>(n)]) + "]"; };
  // node n's order-K coefficient in the unrolled kernels: its local or its row
  const auto cur = [&](int n) {
    return transient[static_cast<std::size_t>(n)] ? "v" + std::to_string(n) : W(n) + "[K]";
  };
  // the copies of node n's order-K coefficient that the unrolled kernels read
  const auto copies = [&](int n) {
    std::string out;
    if (rev[static_cast<std::size_t>(n)] >= 0) out += "    " + WR(n) + "[31 - K] = " + W(n) + "[K];\n";
    if (du[static_cast<std::size_t>(n)] >= 0) out += "    " + WD(n) + "[K] = T(K) * " + W(n) + "[K];\n";
    return out;
  };
  const auto C = [&](int n) { return "c[" + std::to_string(cidx[static_cast<std::size_t>(n)]) + "]"; };
  // the order-k coefficient of an output (a row, or a constant: c at k = 0, 0 above)
  const auto coefficient = [&](int n) {
    return tape.is_constant(n) ? "(k == 0 ? " + C(n) + " : T(0))" : W(n) + "[k]";
  };

  os << "template <class S>\nstruct TaylorKernel<" << model_template << "<S>> {\n";
  os << "  static constexpr std::uint64_t kSignature = " << tape.signature() << "ull;\n";
  os << "  static constexpr int kStateSize = " << N << ";\n";
  os << "  static constexpr int kEventCount = " << tape.event_count << ";\n";
  os << "  static constexpr int kRows = " << fixed_rows << ";  // " << rows << " rows, the rest their copies\n";
  os << "  static constexpr int kConstants = " << consts << ";\n";
  os << "  static constexpr int kNodes = " << n_nodes << ";  // recorded, constants included\n";
  // the statements of every live node at one order, as the run-time-order kernel spells them (order k, the
  // recurrences called with k and the reciprocals inv) or the lane kernels (taylor_lanes.hpp: a compile-time order
  // K, the sums spelled out): one walk of the tape, two spellings of its calls
  const auto order_statements = [&](bool lanes) {
    const std::string k = lanes ? "K" : "k";
    // the lane kernels keep transient nodes in locals, as the unrolled ones (nodes_at writes every row)
    const auto local = [&](int n) { return lanes && transient[static_cast<std::size_t>(n)]; };
    const auto at = [&](int n) { return local(n) ? "v" + std::to_string(n) : W(n) + "[" + k + "]"; };
    const auto cst = [&](int n) { return "(" + k + " == 0 ? " + C(n) + (lanes ? " : T(0.0))" : " : T(0))"); };
    // f(args) at this order: f_k<K>(args), or f(args, k[, inv]) with the series' reciprocals
    const auto call = [&](const std::string& f, const std::string& args, bool inv = false) {
      return lanes ? f + "_k<K>(" + args + ")" : f + "(" + args + ", k" + (inv ? ", inv)" : ")");
    };
    for (int n = 0; n < n_nodes; ++n) {
      const Node& d = tape.node(n);
      if (row[static_cast<std::size_t>(n)] < 0 || d.op == Op::state || d.op == Op::time) continue;
      const std::string w = local(n) ? "    const T " + at(n) + " = " : "    " + at(n) + " = ";
      switch (d.op) {
        case Op::add: os << w << at(d.a) << " + " << at(d.b) << ";\n"; break;
        case Op::sub: os << w << at(d.a) << " - " << at(d.b) << ";\n"; break;
        case Op::mul: os << w << call("cauchy", W(d.a) + ", " + W(d.b)) << ";\n"; break;
        case Op::square: os << w << call("square", W(d.a)) << ";\n"; break;
        case Op::div: os << w << call("quotient", at(d.a) + ", " + W(d.b) + ", " + W(n)) << ";\n"; break;
        case Op::add_c: os << w << at(d.a) << " + " << cst(d.b) << ";\n"; break;
        case Op::c_sub: os << w << cst(d.b) << " - " << at(d.a) << ";\n"; break;
        case Op::mul_c: os << w << C(d.b) << " * " << at(d.a) << ";\n"; break;
        case Op::c_div: os << w << call("quotient", cst(d.b) + ", " + W(d.a) + ", " + W(n)) << ";\n"; break;
        case Op::sin: os << "    " << call("sin_cos", W(d.a) + ", " + W(n) + ", " + W(d.b), true) << ";\n"; break;
        case Op::cos: break;  // with its sin
        case Op::exp: os << w << call(lanes ? "exp" : "exp_series", W(d.a) + ", " + W(n), true) << ";\n"; break;
        default: break;
      }
    }
  };
  // the unrolled (fixed-order) statements: dot products over contiguous rows
  const auto fixed_statements = [&]() {
    for (int n = 0; n < n_nodes; ++n) {
      const Node& d = tape.node(n);
      if ((d.op == Op::state || d.op == Op::time) && row[static_cast<std::size_t>(n)] >= 0) os << copies(n);
    }
    for (int n = 0; n < n_nodes; ++n) {
      const Node& d = tape.node(n);
      if (row[static_cast<std::size_t>(n)] < 0 || d.op == Op::state || d.op == Op::time) continue;
      const std::string w = transient[static_cast<std::size_t>(n)] ? "    const T v" + std::to_string(n) + " = "
                                                                   : "    " + W(n) + "[K] = ";
      const auto cst = [&](int m) { return "(K == 0 ? " + C(m) + " : T(0))"; };
      switch (d.op) {
        case Op::add: os << w << cur(d.a) << " + " << cur(d.b) << ";\n"; break;
        case Op::sub: os << w << cur(d.a) << " - " << cur(d.b) << ";\n"; break;
        case Op::mul: {
          const int r = reversed_operand[static_cast<std::size_t>(n)], o = r == d.b ? d.a : d.b;
          os << w << "conv_dot<K>(" << W(o) << ", &" << WR(r) << "[31 - K]);\n";
          break;
        }
        case Op::square: os << w << "square_dot<K>(" << W(d.a) << ", &" << WR(d.a) << "[31 - K]);\n"; break;
        case Op::div:
          os << w << "(" << cur(d.a) << " - dot_last<K>(&" << W(d.b) << "[1], &" << WR(n) << "[32 - K])) / " << W(d.b)
             << "[0];\n";
          break;
        case Op::c_div:
          os << w << "(" << cst(d.b) << " - dot_last<K>(&" << W(d.a) << "[1], &" << WR(n) << "[32 - K])) / " << W(d.a)
             << "[0];\n";
          break;
        case Op::add_c: os << w << cur(d.a) << " + " << cst(d.b) << ";\n"; break;
        case Op::c_sub: os << w << cst(d.b) << " - " << cur(d.a) << ";\n"; break;
        case Op::mul_c: os << w << C(d.b) << " * " << cur(d.a) << ";\n"; break;
        case Op::sin:
          os << "    sin_cos_dot<K>(" << W(d.a) << ", &" << WD(d.a) << "[1], &" << WR(n) << "[32 - K], &" << WR(d.b)
             << "[32 - K], " << W(n) << ", " << W(d.b) << ");\n";
          os << copies(d.b);
          break;
        case Op::cos: continue;  // with its sin (its copies too)
        case Op::exp:
          os << "    " << W(n) << "[K] = exp_dot<K>(" << W(d.a) << ", &" << WD(d.a) << "[1], &" << WR(n)
             << "[32 - K]);\n";
          break;
        default: break;
      }
      os << copies(n);
    }
  };
  const auto state_updates = [&](const std::string& indent, const std::string& k, const std::string& inv,
                                 bool locals = false) {
    for (int i = 0; i < N; ++i) {
      const int o = tape.outputs[static_cast<std::size_t>(i)];
      const std::string f = tape.is_constant(o) ? "(" + k + " == 0 ? " + C(o) + " : T(0))"
                            : locals                        ? cur(o)
                                                            : W(o) + "[" + k + "]";
      os << indent << "w[" << i << "][" << k << " + 1] = " << inv << " * " << f << ";\n";
    }
  };
  os << "  /// The order-k coefficients of every live node, from the state's coefficients up to order k.\n";
  os << "  template <class T>\n  static void nodes_at(const T* c, T (*w)[detail::taylor::kStride], const T* inv, "
        "int k) {\n";
  os << "    using namespace gyro::detail::taylor;\n    (void)c, (void)inv;\n";
  order_statements(false);
  os << "  }\n";
  os << "  /// nodes_at for a compile-time order K: the recurrences unrolled.\n";
  os << "  template <int K, class T>\n  [[gnu::noinline]] static void nodes_k(const T* c, T (*w)[detail::taylor::kStride]) "
        "{\n    using namespace gyro::detail::taylor;\n    (void)c;\n";
  fixed_statements();
  state_updates("    ", "K", "(T(1) / T(K + 1))", true);
  os << "  }\n";
  // the same compiled for AVX2 + FMA, chosen at run time when the processor has them (the default build is
  // x86-64 baseline): a fused multiply-add per term of the convolutions
  os << "#if defined(__x86_64__) && !defined(__AVX2__)\n";
  os << "  template <int K, class T>\n  [[gnu::noinline, gnu::target(\"avx2,fma\")]] static void nodes_k_fma(const T* c, "
        "T (*w)[detail::taylor::kStride]) {\n    using namespace gyro::detail::taylor;\n    (void)c;\n";
  fixed_statements();
  state_updates("    ", "K", "(T(1) / T(K + 1))", true);
  os << "  }\n";
  os << "  template <int P, class T>\n  static void series_fixed_fma(const T* c, T (*w)[detail::taylor::kStride]) {\n"
        "    [&]<int... K>(std::integer_sequence<int, K...>) { (nodes_k_fma<K>(c, w), ...); }"
        "(std::make_integer_sequence<int, P>{});\n  }\n";
  os << "  static bool has_fma() {\n    static const bool yes = __builtin_cpu_supports(\"avx2\") && "
        "__builtin_cpu_supports(\"fma\");\n    return yes;\n  }\n";
  os << "#else\n  static constexpr bool has_fma() { return false; }\n";
  os << "  template <int P, class T>\n  static void series_fixed_fma(const T*, T (*)[detail::taylor::kStride]) {}\n";
  os << "#endif\n";
  os << "  template <int P, class T>\n  static void series_fixed(const T* c, T (*w)[detail::taylor::kStride]) {\n"
        "    [&]<int... K>(std::integer_sequence<int, K...>) { (nodes_k<K>(c, w), ...); }"
        "(std::make_integer_sequence<int, P>{});\n  }\n";
  os << "  /// The state's coefficients 1..p from row i's coefficient 0 (x_i) and the time row (t, 1, 0, ...):\n"
        "  /// x_{k+1} = f_k / (k + 1), order by order; double at orders 2..kMaxUnrolledOrder unrolled.\n";
  os << "  template <class T>\n  static void series(const T* c, T (*w)[detail::taylor::kStride], const T* inv, int "
        "p) {\n";
  // the sanitizer build (GYRO_SANITIZE) leaves the unrolled kernels out, as DOP853 its flattened stages: it checks
  // the rows through the loop below, at a fraction of the compile time
  os << "#if !defined(__SANITIZE_ADDRESS__)\n";
  os << "    if constexpr (std::is_same_v<T, double>) {\n      if (has_fma()) {\n        switch (p) {\n";
  for (int P = 2; P <= kMaxUnrolledOrder; ++P)
    os << "          case " << P << ": return series_fixed_fma<" << P << ">(c, w);\n";
  os << "          default: break;\n        }\n      }\n      switch (p) {\n";
  for (int P = 2; P <= kMaxUnrolledOrder; ++P)
    os << "        case " << P << ": return series_fixed<" << P << ">(c, w);\n";
  os << "        default: break;\n      }\n    }\n#endif\n";
  os << "    for (int k = 0; k < p; ++k) {\n      nodes_at(c, w, inv, k);\n";
  state_updates("      ", "k", "inv[k + 1]");
  os << "    }\n  }\n";
  os << "  /// Order K on lanes of trajectories (taylor_lanes.hpp; T = Lanes<L>, rows of S coefficients): inlined into\n"
        "  /// the lane kernels that a TU compiles per instruction set; the rows as in series, their copies unused.\n";
  os << "  template <int K, int Stride, class T>\n  [[gnu::always_inline]] static inline void lanes_k(const T* c, "
        "T (*w)[Stride]) {\n    using namespace gyro::detail::taylor;\n    (void)c;\n";
  order_statements(true);
  state_updates("    ", "K", "T(1.0 / (K + 1))", true);
  os << "  }\n";
  os << "  /// The order-k coefficient of event function i (after series and nodes_at(p) for k = p).\n";
  os << "  template <class T>\n  static T event_coefficient(const T* c, const T (*w)[detail::taylor::kStride], int i, int "
        "k) {\n    (void)c, (void)w, (void)i, (void)k;\n    switch (i) {\n";
  for (int e = 0; e < tape.event_count; ++e)
    os << "      case " << e << ": return " << coefficient(tape.outputs[static_cast<std::size_t>(N + e)]) << ";\n";
  os << "      default: return T(0);\n    }\n  }\n};\n";
}

/// Declares the lane kernels of `model_type` (e.g. "gyro::CardanGyro<double>"), which a TU compiles
/// (taylor_lanes.hpp: TaylorLaneKernel).
inline void emit_lane_kernel_declaration(std::ostream& os, const std::string& model_type) {
  os << "/// The lane kernels of " << model_type << ", compiled apart for AVX2 and AVX-512 (gyro::taylor_lanes).\n";
  os << "template <>\nstruct TaylorLaneKernel<" << model_type << "> {\n  static int width();\n";
  for (int L : {4, 8}) {
    const std::string lanes = "Lanes<" + std::to_string(L) + ">";
    os << "  static void series(const " << lanes << "* c, " << lanes << " (*w)[detail::taylor::kLaneStride], int p);\n";
    os << "  static void step(LaneStep<" << L << ", " << model_type << "::kStateSize>& s, const " << lanes
       << " (*w)[detail::taylor::kLaneStride]);\n";
  }
  os << "};\n";
}

/// The opening of a generated header: what every kernel needs.
inline void emit_prologue(std::ostream& os, const std::vector<std::string>& includes) {
  os << "// Generated at build time by gyro's Taylor kernel generator (gyro/ode/taylor_codegen.hpp). Do not edit.\n"
        "#pragma once\n#include <cstdint>\n#include <type_traits>\n#include <utility>\n#include \"gyro/ode/detail/taylor_series.hpp\"\n"
        "#include \"gyro/ode/taylor_kernel.hpp\"\n#include \"gyro/ode/taylor_lanes.hpp\"\n";
  for (const auto& inc : includes) os << "#include \"" << inc << "\"\n";
  os << "namespace gyro {\n";
}
inline void emit_epilogue(std::ostream& os) { os << "}  // namespace gyro\n"; }

}  // namespace gyro::taylor
