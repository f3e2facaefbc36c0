#include "gyro/models/cardan_gyro.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/ode/dop853.hpp"

// The generic model checks (finite RHS, long double against double, the first integral's rate along the RHS,
// bad parameters) are in tests/models/conformance_test.cpp.

using Catch::Matchers::WithinAbs;
using gyro::CardanGyro;
using gyro::CardanInertias;
using gyro::CardanInitial;
using gyro::CardanParameters;
using V3 = Eigen::Matrix<long double, 3, 1>;

namespace {

/// An independent derivation of (1.1)–(1.2): the Routhian of the three bodies in the base frame,
/// built from the raw inertias, differentiated numerically. Returns (α̈, β̈).
struct Routhian {
  CardanInertias in;
  long double L(const Eigen::Matrix<long double, 4, 1>& s) const {
    const long double al = s[0], be = s[1], ad = s[2], bd = s[3];
    const V3 X(1, 0, 0), Z(0, 0, 1);
    const V3 e(std::cos((long double)in.phi), 0, std::sin((long double)in.phi));
    const V3 x2(std::cos(al), std::sin(al), 0), y2(-std::sin(al), std::cos(al), 0);
    const V3 x1 = std::cos(be) * x2 + std::sin(be) * Z, y1 = y2, z1 = -std::sin(be) * x2 + std::cos(be) * Z;
    const V3 w2 = (long double)in.omega * e + ad * Z;  // outer frame: base rate + α̇ about Z
    const V3 w1 = w2 - bd * y2;                        // inner frame: + β̇ about −y2
    const auto sq = [](long double v) { return v * v; };
    const long double T2 = 0.5L * (in.I2x * sq(w2.dot(x2)) + in.I2y * sq(w2.dot(y2)) + in.I2z * sq(w2.dot(Z)));
    const long double T1 = 0.5L * (in.I1x * sq(w1.dot(x1)) + in.I1y * sq(w1.dot(y1)) + in.I1z * sq(w1.dot(z1)));
    const long double Tr = 0.5L * in.I0 * (sq(w1.dot(y1)) + sq(w1.dot(z1)));    // rotor, equatorial part
    const long double gyroscopic = in.I * in.Omega * w1.dot(x1);                // Routhian term of the free spin
    const long double V = in.m * in.g * (in.omega * in.lambda) * std::sin(be);  // l = ωλ along x1, gravity −Z
    (void)X;
    return T2 + T1 + Tr + gyroscopic - V;
  }
  Eigen::Matrix<long double, 2, 1> accelerations(const Eigen::Matrix<long double, 4, 1>& s) const {
    const long double h = 1e-5L;
    const auto d = [&](int i, long double step) {
      Eigen::Matrix<long double, 4, 1> u = s;
      u[i] += step;
      return u;
    };
    const auto dL = [&](const Eigen::Matrix<long double, 4, 1>& u, int i) {  // ∂L/∂u_i, central
      Eigen::Matrix<long double, 4, 1> p = u, m = u;
      p[i] += h, m[i] -= h;
      return (L(p) - L(m)) / (2 * h);
    };
    Eigen::Matrix<long double, 2, 2> M, C;
    Eigen::Matrix<long double, 2, 1> Lq;
    for (int i = 0; i < 2; ++i) {
      Lq[i] = dL(s, i);
      for (int j = 0; j < 2; ++j) {
        M(i, j) = (dL(d(2 + j, h), 2 + i) - dL(d(2 + j, -h), 2 + i)) / (2 * h);
        C(i, j) = (dL(d(j, h), 2 + i) - dL(d(j, -h), 2 + i)) / (2 * h);
      }
    }
    const Eigen::Matrix<long double, 2, 1> rhs = Lq - C * s.tail<2>();
    const long double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
    return {(M(1, 1) * rhs[0] - M(0, 1) * rhs[1]) / det, (M(0, 0) * rhs[1] - M(1, 0) * rhs[0]) / det};
  }
};

CardanInertias heavy_frames() {
  CardanInertias in;
  in.I = 1.0, in.I0 = 0.62;
  in.I1x = 0.15, in.I1y = 0.45, in.I1z = 0.55;
  in.I2x = 0.7, in.I2y = 0.35, in.I2z = 0.9;
  in.m = 0.8, in.g = 9.81, in.lambda = 0.01;
  in.phi = 0.7, in.omega = 0.9, in.Omega = 2.5;  // ω comparable to Ω: the ω p and ω²Ψ terms are large
  return in;
}

}  // namespace

TEST_CASE("equations (1.1)-(1.2) agree with a Routhian derived from the raw inertias", "[models][cardan]") {
  const CardanInertias in = heavy_frames();
  const CardanGyro<long double> g(in.parameters());
  const Routhian ref{in};
  // central differences with h = 1e-5 in long double: truncation ~h² ~ 1e-10 relative
  constexpr long double kRel = 1e-7L;
  for (const auto& s : {Eigen::Matrix<long double, 4, 1>(0.3L, 0.2L, 0.4L, -0.7L),
                        Eigen::Matrix<long double, 4, 1>(2.1L, -0.9L, -1.3L, 0.25L),
                        Eigen::Matrix<long double, 4, 1>(-1.0L, 1.2L, 0.05L, 2.0L)}) {
    CardanGyro<long double>::State dx;
    g.rhs(0, s, dx);
    const auto acc = ref.accelerations(s);
    // the Routhian is in physical units; the model is divided by I
    CHECK_THAT(double(dx[2] - acc[0]), WithinAbs(0, double(kRel * (1 + std::abs(acc[0])))));
    CHECK_THAT(double(dx[3] - acc[1]), WithinAbs(0, double(kRel * (1 + std::abs(acc[1])))));
  }
}

TEST_CASE("the analytic derivatives of Phi, Psi and F match finite differences", "[models][cardan]") {
  const CardanGyro<long double> g(heavy_frames().parameters());
  const long double h = 1e-6L, al = 0.7L, be = -0.4L;
  constexpr long double kTol = 1e-9L;  // central differences: error ~h² |F'''| ≪ 1e-9
  const auto dA = [&](auto fn) { return (fn(al + h, be) - fn(al - h, be)) / (2 * h); };
  const auto dB = [&](auto fn) { return (fn(al, be + h) - fn(al, be - h)) / (2 * h); };
  const auto Phi = [&](long double a, long double b) { return g.Phi(a, b); };
  const auto Psi = [&](long double a, long double b) { return g.Psi(a, b); };
  const auto F = [&](long double a, long double b) { return g.F(a, b); };
  // the long double differences are compared in double (their size, ~1e-10, loses nothing in the conversion)
  const double tol = double(kTol);
  CHECK_THAT(double(dA(Phi) - g.Phi_alpha(al, be)), WithinAbs(0, tol));
  CHECK_THAT(double(dB(Phi) - g.Phi_beta(al, be)), WithinAbs(0, tol));
  CHECK_THAT(double(dA(Psi) - g.Psi_alpha(al, be)), WithinAbs(0, tol));
  CHECK_THAT(double(dB(Psi) - g.Psi_beta(al, be)), WithinAbs(0, tol));
  CHECK_THAT(double(dA(F) - g.F_alpha(al, be)), WithinAbs(0, tol * double(g.Omega())));
  const auto Fa = [&](long double a, long double b) { return g.F_alpha(a, b); };
  const auto Fb = [&](long double a, long double b) { return g.F_beta(a, b); };
  const auto H = gyro::F_hessian(g, al, be);
  CHECK_THAT(double(dA(Fa) - H.aa), WithinAbs(0, tol));
  CHECK_THAT(double(dB(Fa) - H.ab), WithinAbs(0, tol));
  CHECK_THAT(double(dB(Fb) - H.bb), WithinAbs(0, tol));
  CHECK_THAT(double((g.f(be + h) - g.f(be - h)) / (2 * h) - g.df(be)), WithinAbs(0, tol));
}

TEST_CASE("the fast-time form (1.5)-(1.6) is the same motion in tau = omega t", "[models][cardan]") {
  CardanParameters p;
  p.omega = 0.5, p.Omega = 200;
  const CardanGyro<double> g(p);
  const gyro::CardanGyroFastTime<double> fast(p);
  const auto x0 = CardanInitial::released(0.3, 0.2).state(g);
  const gyro::CardanGyroFastTime<double>::State y0(x0[0], x0[1], x0[2] / p.omega, x0[3] / p.omega);
  gyro::Dop853Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-12;
  const auto a = gyro::integrate_dop853(g, 0.0, x0, 2.0, gyro::NoObserver{}, o);
  const auto b = gyro::integrate_dop853(fast, 0.0, y0, 2.0 * p.omega, gyro::NoObserver{}, o);
  // both to rtol 1e-12 over ~100 nutation cycles: agreement to ~1e-9
  CHECK_THAT(a.x[0], WithinAbs(b.x[0], 1e-9));
  CHECK_THAT(a.x[1], WithinAbs(b.x[1], 1e-9));
  CHECK_THAT(a.x[2], WithinAbs(p.omega * b.x[2], 1e-9 * p.Omega * p.mu()));
}

TEST_CASE("the first integral (1.4) holds over 1e4 nutation cycles and the end state converges", "[models][cardan]") {
  CardanParameters p;
  p.omega = 1, p.Omega = 1e3;  // μ = 1e-3
  const CardanGyro<double> g(p);
  const auto x0 = CardanInitial::released(0.3, 0.2).state(g);
  const double A = g.nutation_frequency(0.2), t_end = 1e4 * 2 * M_PI / A;
  // reference: the same model in long double, rtol 1e-17
  const CardanGyro<long double> gl(p);
  gyro::Dop853Options ref_opt;
  ref_opt.tolerances.rtol = 1e-17, ref_opt.tolerances.atol = 1e-19;
  const auto ref =
      gyro::integrate_dop853(gl, 0.0L, x0.cast<long double>(), (long double)t_end, gyro::NoObserver{}, ref_opt);
  const double E0 = g.first_integral(0, x0);
  double previous = 1;
  for (double tol : {1e-8, 1e-10, 1e-12}) {
    gyro::Dop853Options o;
    o.tolerances.rtol = tol, o.tolerances.atol = tol;
    const auto r = gyro::integrate_dop853(g, 0.0, x0, t_end, gyro::NoObserver{}, o);
    const double err = (r.x.cast<long double>() - ref.x).head<2>().lpNorm<Eigen::Infinity>();
    const double drift = std::abs(g.first_integral(r.t, r.x) - E0) / std::abs(E0);
    INFO("rtol " << tol << ": end error " << err << ", first-integral drift " << drift);
    // 1e4 cycles of ~17 steps: global error ~ steps × tol; the invariant drifts no faster
    CHECK(err < 2e6 * tol);
    CHECK(drift < 2e6 * tol);
    CHECK(err < previous / 20);  // two decades of tolerance buy more than a decade of accuracy
    previous = err;
  }
}
