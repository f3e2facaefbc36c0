#include "gyro/ode/taylor_tape.hpp"

// The recorded DAG of the Taylor driver (include/gyro/ode/taylor_tape.hpp) and its factoring pass: the factored
// tape computes the function the model's rhs computes, with fewer series products, and its structure does not
// depend on the parameter values (one generated kernel serves every parameter set).

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "ode/taylor_models.hpp"

namespace {

using gyro::taylor::Op;
using gyro::taylor::Tape;

/// Every node's value at (t, x), by a plain walk of the tape in long double (an interpreter independent of the
/// generated kernels).
std::vector<long double> evaluate(const Tape<double>& tape, long double t, const std::vector<long double>& x) {
  std::vector<long double> v(tape.nodes.size(), 0);
  for (std::size_t n = 0; n < tape.nodes.size(); ++n) {
    const auto& d = tape.nodes[n];
    const auto a = [&] { return v[static_cast<std::size_t>(d.a)]; };
    const auto b = [&] { return v[static_cast<std::size_t>(d.b)]; };
    const auto c = [&] { return static_cast<long double>(tape.values[static_cast<std::size_t>(d.b)]); };
    switch (d.op) {
      case Op::constant: v[n] = tape.values[n]; break;
      case Op::time: v[n] = t; break;
      case Op::state: v[n] = x[static_cast<std::size_t>(d.a)]; break;
      case Op::add: v[n] = a() + b(); break;
      case Op::sub: v[n] = a() - b(); break;
      case Op::mul: v[n] = a() * b(); break;
      case Op::square: v[n] = a() * a(); break;
      case Op::div: v[n] = a() / b(); break;
      case Op::add_c: v[n] = a() + c(); break;
      case Op::c_sub: v[n] = c() - a(); break;
      case Op::mul_c: v[n] = a() * c(); break;
      case Op::c_div: v[n] = c() / a(); break;
      case Op::sin: v[n] = std::sin(a()); break;
      case Op::cos: v[n] = std::cos(a()); break;
      case Op::exp: v[n] = std::exp(a()); break;
    }
  }
  return v;
}

/// The series products (mul, square, div, c_div: each a convolution per order) the outputs depend on.
int products(const Tape<double>& tape) {
  const std::vector<char> live = tape.live();
  int count = 0;
  for (std::size_t n = 0; n < tape.nodes.size(); ++n) {
    const Op op = tape.nodes[n].op;
    count += live[n] && (op == Op::mul || op == Op::square || op == Op::div || op == Op::c_div);
  }
  return count;
}

/// The factored and the recorded tape of `model` agree at random states: the same real function evaluated in two
/// association orders, each within n·ε·(its largest intermediate) of the exact value (forward error of n
/// roundings; n ≤ the node count), so they agree within the sum of both bounds.
template <class M>
void check_same_function(const M& model, int states, double spread) {
  const Tape<double> raw = gyro::taylor::record<double>(model, false);
  const Tape<double> factored = gyro::taylor::record<double>(model);
  REQUIRE(raw.outputs.size() == factored.outputs.size());
  REQUIRE(raw.state_count == factored.state_count);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-spread, spread);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int s = 0; s < states; ++s) {
    std::vector<long double> x(static_cast<std::size_t>(raw.state_count));
    for (auto& xi : x) xi = u(rng);
    const long double t = u(rng);
    const auto vr = evaluate(raw, t, x), vf = evaluate(factored, t, x);
    long double scale = 0;
    for (long double v : vr) scale = std::max(scale, std::abs(v));
    for (long double v : vf) scale = std::max(scale, std::abs(v));
    const double n = static_cast<double>(raw.nodes.size() + factored.nodes.size());
    for (std::size_t o = 0; o < raw.outputs.size(); ++o) {
      const long double a = vr[static_cast<std::size_t>(raw.outputs[o])], b = vf[static_cast<std::size_t>(factored.outputs[o])];
      CHECK(static_cast<double>(std::abs(a - b)) <= n * eps * static_cast<double>(scale));
    }
  }
}

/// ẋ0 = x0 x1 + x0 x2 x3 (a factor shared by two products), ẋ1 = 3 x2 · (1/x3) (a reciprocal the model computed),
/// ẋ2 = p + p x2 with p = x1 x2 (a product used again, by ẋ3 = p: it must stay one node).
template <class S = double>
struct Factorable {
  using Scalar = S;
  static constexpr int kStateSize = 4;
  using State = Eigen::Matrix<S, 4, 1>;
  template <class NewScalar>
  Factorable<NewScalar> cast() const {
    return {};
  }
  void rhs(S, const State& x, State& dx) const {
    const S inv = S(1) / x[3];
    const S p = x[1] * x[2];
    dx[0] = x[0] * x[1] + x[0] * x[2] * x[3];
    dx[1] = S(3) * x[2] * inv;
    dx[2] = p + p * x[2];
    dx[3] = p;
  }
};

}  // namespace

TEST_CASE("the factored tape computes the model's function", "[ode][taylor][tape]") {
  gyro::CardanParameters p;
  check_same_function(gyro::CardanGyro<double>(p), 200, 3.0);
  p.Omega = 100, p.a = 0.05, p.phi = 0.7, p.S = 0;
  check_same_function(gyro::CardanGyro<double>(p), 200, 3.0);
  check_same_function(gyro::test::SeriesProbe<double>{}, 50, 0.9);  // |t| < 1: 1/(1 + t)² stays finite
  check_same_function(gyro::test::Pendulum<double>{2.5, 0.3}, 50, 3.0);
  check_same_function(Factorable<double>{}, 50, 3.0);
}

TEST_CASE("factoring takes shared factors out of sums and fuses reciprocals, and keeps shared nodes",
          "[ode][taylor][tape]") {
  const Tape<double> raw = gyro::taylor::record<double>(Factorable<double>{}, false);
  const Tape<double> factored = gyro::taylor::record<double>(Factorable<double>{});
  // recorded: x0x1, x0x2, (x0x2)x3, 1/x3, x2·(1/x3), p, p x2 = 7; factored: x2x3, x0(x1 + x2x3), x2/x3 (the
  // reciprocal and its product are one quotient), p, p(1 + x2) = 5
  CHECK(products(raw) == 7);
  CHECK(products(factored) == 5);
  const auto count = [&](Op op) {
    int c = 0;
    for (const auto& d : factored.nodes) c += d.op == op;
    return c;
  };
  CHECK(count(Op::c_div) == 0);
  CHECK(count(Op::div) == 1);
  // ẋ3 is p itself, and ẋ2 = p(1 + x2) reads the same node
  const auto& d2 = factored.node(factored.outputs[2]);
  REQUIRE(d2.op == Op::mul);
  CHECK((d2.a == factored.outputs[3] || d2.b == factored.outputs[3]));

  // the Cardan gyro's rhs (1.2): fewer products than as written, each of which costs a convolution per order
  const Tape<double> cardan_raw = gyro::taylor::record<double>(gyro::CardanGyro<double>({}), false);
  const Tape<double> cardan = gyro::taylor::record<double>(gyro::CardanGyro<double>({}));
  CHECK(products(cardan) < products(cardan_raw));
}

TEST_CASE("the factored structure is the same for every parameter set", "[ode][taylor][tape]") {
  // the generated kernel reads the constants from a tape recorded with the run's values: its structure must not
  // depend on them, zeros and ones included (φ = 0: cos φ = 1, sin φ = 0; a = 0; S = 0)
  gyro::CardanParameters p, q;
  q.phi = 0, q.a = 0, q.S = 0, q.Omega = 1, q.omega = 1e-3;
  const auto a = gyro::taylor::record<double>(gyro::CardanGyro<double>(p));
  const auto b = gyro::taylor::record<double>(gyro::CardanGyro<double>(q));
  CHECK(a.signature() == b.signature());
  CHECK(a.signature() == gyro::taylor::record<long double>(gyro::CardanGyro<long double>(q)).signature());
}
