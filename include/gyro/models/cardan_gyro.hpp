#pragma once
/// @file
/// The gyroscope in a Cardan suspension on a uniformly rotating base (Smolitsky 1967, seed 000).
///
/// Base axes X, Y, Z (Z = outer-frame axis); the base rotates at ω > 0 about e = cos φ X + sin φ Z.
/// α: rotation of the outer frame about Z; β: rotation of the inner frame about −y2, so the rotor axis
/// is x1 = cos β (cos α X + sin α Y) + sin β Z and cos γ = e·x1 = sin φ sin β + cos φ cos α cos β.
/// The axisymmetric rotor turns freely about x1 with conserved total axial rate Ω (either sign).
///
/// Equations of motion (1.1)–(1.2), exact within this geometry:
///   f α̈ + f′ α̇ β̇ + (Ω cos β + ω p) β̇ + ω F_α = 0
///   P β̈ − ½ f′ α̇² − (Ω cos β + ω p) α̇ + ω F_β = 0
/// with f = Q − R sin²β, κ = a − sin φ, Φ = κ sin β − cos φ cos α cos β,
/// Ψ = ½[R cos²γ + S cos²φ sin²α], p = (R − P) cos φ cos α − 2R cos β cos γ, F = ΩΦ + ωΨ.
/// First integral (1.4): f α̇² + P β̇² + 2ωF = const.
///
/// State: (α [rad], β [rad], α̇ [rad/s], β̇ [rad/s]); time t in seconds.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "gyro/errors.hpp"

namespace gyro {

/// Dimensionless parameters of the Cardan gyro (section 1 of the paper). Validated by CardanGyro.
struct CardanParameters {
  double P = 1.2;        ///< (I0 + I1y)/I: inertia about the inner-frame axis over the rotor's axial inertia
  double Q = 1.5;        ///< (I0 + I1z + I2z)/I
  double R = 1.1;        ///< (I0 + I1z − I1x)/I
  double S = 0.2;        ///< (I1z − I1y + I2x − I2y)/I
  double a = 0.0;        ///< mgλ/(IΩ): the imbalance (pendulosity) parameter
  double phi = 0.5;      ///< φ [rad]: e makes the angle π/2 − φ with Z (the latitude for a vertical Z)
  double omega = 1.0;    ///< ω [rad/s] > 0: base rate
  double Omega = 1.0e4;  ///< Ω [rad/s] ≠ 0: total axial rate of the rotor (sign = η)

  /// @throws InvalidParameter naming the first parameter that is non-finite or out of range.
  void validate() const {
    detail::require_finite("P", P);
    detail::require_finite("Q", Q);
    detail::require_finite("R", R);
    detail::require_finite("S", S);
    detail::require_finite("a", a);
    detail::require_finite("phi", phi);
    detail::require_positive("omega", omega);
    detail::require_finite("Omega", Omega);
    if (Omega == 0) throw InvalidParameter("Omega", "a rotor rate != 0", "0");
    if (!(P > 0)) throw InvalidParameter("P", "a value > 0", detail::format_value(P));
    // f(β) = Q − R sin²β takes its minimum Q − max(R, 0) on [−π/2, π/2]
    const double fmin = Q - std::max(R, 0.0);
    if (!(fmin > 0))
      throw InvalidParameter("Q", "f(beta) = Q - R sin^2(beta) > 0 for all beta (Q > max(R, 0))",
                             "Q = " + detail::format_value(Q) + ", R = " + detail::format_value(R) +
                                 " (f = " + detail::format_value(fmin) + " at beta = " + (R > 0 ? "pi/2)" : "0)"));
    if (std::abs(phi) > std::numbers::pi / 2) throw InvalidParameter("phi", "|phi| <= pi/2", detail::format_value(phi));
  }
  /// μ = ω/Ω, the small parameter of the fast-time form (1.5)–(1.6).
  double mu() const { return omega / Omega; }
};

/// Physical description: principal moments of inertia about the gimbal centre [kg·m²], the rotor
/// block's mass m [kg], g [m/s²] and λ [m·s] (the centre of mass sits l = ωλ along the rotor axis).
struct CardanInertias {
  double I = 1, I0 = 0.6;                  ///< rotor: axial, equatorial
  double I1x = 0.1, I1y = 0.6, I1z = 0.6;  ///< inner frame (x1 along the rotor axis, y1 the β axis)
  double I2x = 0.3, I2y = 0.1, I2z = 0.3;  ///< outer frame (z2 = Z)
  double m = 0, g = 9.80665, lambda = 0;
  double phi = 0.5, omega = 1, Omega = 1e4;

  /// ω of the Earth's sidereal rotation [rad/s].
  static constexpr double kEarthRate = 7.2921150e-5;
  /// The instrument of `gyro cardan --scenario earth`: a balanced 1000 rev/s rotor in a gimbal whose outer
  /// axis is vertical, at latitude 60°, on the rotating Earth (μ = 1.16e-8).
  static CardanInertias earth_instrument() {
    CardanInertias in;
    in.I = 2.0e-4, in.I0 = 1.2e-4;                      // rotor [kg m²]
    in.I1x = 0.3e-4, in.I1y = 0.5e-4, in.I1z = 0.6e-4;  // inner frame
    in.I2x = 0.8e-4, in.I2y = 0.5e-4, in.I2z = 1.0e-4;  // outer frame
    in.m = 0, in.lambda = 0;                            // balanced
    in.phi = std::numbers::pi / 3;
    in.omega = kEarthRate;
    in.Omega = 2 * std::numbers::pi * 1000;
    return in;
  }

  /// The dimensionless parameters; checks positivity and each body's triangle inequalities.
  /// @throws InvalidParameter naming the inertia that violates them.
  CardanParameters parameters() const {
    const auto tri = [](const char* body, double x, double y, double z) {
      for (double v : {x, y, z}) detail::require_positive(body, v);
      if (x > y + z || y > x + z || z > x + y)
        throw InvalidParameter(
            body, "principal moments satisfying the triangle inequality",
            detail::format_value(x) + ", " + detail::format_value(y) + ", " + detail::format_value(z));
    };
    tri("rotor inertias (I, I0, I0)", I, I0, I0);
    tri("inner frame inertias (I1x, I1y, I1z)", I1x, I1y, I1z);
    tri("outer frame inertias (I2x, I2y, I2z)", I2x, I2y, I2z);
    detail::require_non_negative("m", m);
    detail::require_finite("g", g);
    detail::require_finite("lambda", lambda);
    detail::require_finite("Omega", Omega);
    if (Omega == 0) throw InvalidParameter("Omega", "a rotor rate != 0", "0");
    CardanParameters p;
    p.P = (I0 + I1y) / I;
    p.Q = (I0 + I1z + I2z) / I;
    p.R = (I0 + I1z - I1x) / I;
    p.S = (I1z - I1y + I2x - I2y) / I;
    p.a = m * g * lambda / (I * Omega);
    p.phi = phi;
    p.omega = omega;
    p.Omega = Omega;
    p.validate();
    return p;
  }
};

/// The Cardan gyro (1.1)–(1.2) as a model of the common ODE interface, templated on Scalar.
template <class S = double>
class CardanGyro {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 4;
  using State = Eigen::Matrix<S, 4, 1>;

  /// @throws InvalidParameter (see CardanParameters::validate).
  explicit CardanGyro(const CardanParameters& p) : par_(p) {
    using std::cos, std::sin;  // unqualified: a recording scalar's own (the Taylor driver) by ADL
    p.validate();
    P_ = S(p.P), Q_ = S(p.Q), R_ = S(p.R), S_ = S(p.S), a_ = S(p.a);
    cphi_ = cos(S(p.phi)), sphi_ = sin(S(p.phi));
    omega_ = S(p.omega), Omega_ = S(p.Omega);
    kappa_ = a_ - sphi_;
    inv_P_ = S(1) / P_;
  }
  template <class NewScalar>
  CardanGyro<NewScalar> cast() const {
    return CardanGyro<NewScalar>(par_);
  }
  const CardanParameters& parameters() const { return par_; }

  S kappa() const { return kappa_; }  ///< κ = a − sin φ
  S omega() const { return omega_; }
  S Omega() const { return Omega_; }
  S mu() const { return omega_ / Omega_; }

  S f(S beta) const { return Q_ - R_ * std::sin(beta) * std::sin(beta); }  ///< f(β) = Q − R sin²β
  S df(S beta) const { return -R_ * std::sin(2 * beta); }                  ///< f′(β)
  S cos_gamma(S al, S be) const {                                          ///< cos γ = e·x1
    using std::cos, std::sin;
    return sphi_ * sin(be) + cphi_ * cos(al) * cos(be);
  }
  S Phi(S al, S be) const {
    using std::cos, std::sin;
    return kappa_ * sin(be) - cphi_ * cos(al) * cos(be);
  }
  S Phi_alpha(S al, S be) const {
    using std::cos, std::sin;
    return cphi_ * sin(al) * cos(be);
  }
  S Phi_beta(S al, S be) const {
    using std::cos, std::sin;
    return kappa_ * cos(be) + cphi_ * cos(al) * sin(be);
  }
  S Phi_alpha_alpha(S al, S be) const {
    using std::cos, std::sin;
    return cphi_ * cos(al) * cos(be);
  }
  S Phi_alpha_beta(S al, S be) const {
    using std::cos, std::sin;
    return -cphi_ * sin(al) * sin(be);
  }
  S Phi_beta_beta(S al, S be) const {
    using std::cos, std::sin;
    return -kappa_ * sin(be) + cphi_ * cos(al) * cos(be);
  }
  S Psi(S al, S be) const {
    using std::cos, std::sin;
    const S c = cos_gamma(al, be), sa = sin(al);
    return S(0.5) * (R_ * c * c + S_ * cphi_ * cphi_ * sa * sa);
  }
  S Psi_alpha(S al, S be) const {
    using std::cos, std::sin;
    return -R_ * cos_gamma(al, be) * cphi_ * sin(al) * cos(be) +
           S_ * cphi_ * cphi_ * sin(al) * cos(al);
  }
  S Psi_beta(S al, S be) const {
    using std::cos, std::sin;
    return R_ * cos_gamma(al, be) * (sphi_ * cos(be) - cphi_ * cos(al) * sin(be));
  }
  S p(S al, S be) const { return (R_ - P_) * cphi_ * std::cos(al) - 2 * R_ * std::cos(be) * cos_gamma(al, be); }
  S F(S al, S be) const { return Omega_ * Phi(al, be) + omega_ * Psi(al, be); }
  S F_alpha(S al, S be) const { return Omega_ * Phi_alpha(al, be) + omega_ * Psi_alpha(al, be); }
  S F_beta(S al, S be) const { return Omega_ * Phi_beta(al, be) + omega_ * Psi_beta(al, be); }
  /// dF/dt = F_α α̇ + F_β β̇ along a trajectory: its zeros are the marked points (section 4).
  S dF_dt(const State& x) const { return F_alpha(x[0], x[1]) * x[2] + F_beta(x[0], x[1]) * x[3]; }

  /// Equations (1.1)–(1.2). One sincos pair per angle; the rest is arithmetic. 1/f(β) is formed as soon
  /// as sin β is known, so the division runs beside the rest of the arithmetic instead of ending the chain
  /// that the next Runge–Kutta stage waits on.
  void rhs(S /*t*/, const State& x, State& dx) const {
    using std::cos, std::sin;  // unqualified: a recording scalar's own (the Taylor driver) by ADL
    const S sa = sin(x[0]), ca = cos(x[0]), sb = sin(x[1]), cb = cos(x[1]);
    const S ad = x[2], bd = x[3];
    const S c = sphi_ * sb + cphi_ * ca * cb;  // cos γ
    const S inv_fb = S(1) / (Q_ - R_ * sb * sb), dfb = -2 * R_ * sb * cb;
    const S pp = (R_ - P_) * cphi_ * ca - 2 * R_ * cb * c;
    const S G = Omega_ * cb + omega_ * pp;  // Ω cos β + ω p
    const S Fa = Omega_ * cphi_ * sa * cb + omega_ * (-R_ * c * cphi_ * sa * cb + S_ * cphi_ * cphi_ * sa * ca);
    const S Fb = Omega_ * (kappa_ * cb + cphi_ * ca * sb) + omega_ * R_ * c * (sphi_ * cb - cphi_ * ca * sb);
    dx[0] = ad;
    dx[1] = bd;
    dx[2] = -(dfb * ad * bd + G * bd + omega_ * Fa) * inv_fb;
    dx[3] = (S(0.5) * dfb * ad * ad + G * ad - omega_ * Fb) * inv_P_;
  }

  /// The first integral (1.4): f α̇² + P β̇² + 2ωF [rad²/s²]; constant along exact solutions.
  S first_integral(S /*t*/, const State& x) const {
    return f(x[1]) * x[2] * x[2] + P_ * x[3] * x[3] + 2 * omega_ * F(x[0], x[1]);
  }

  /// The nutation frequency A = Ω cos β0 / √(P f(β0)) [rad/s] (section 3).
  S nutation_frequency(S beta0) const { return Omega_ * std::cos(beta0) / std::sqrt(P_ * f(beta0)); }
  /// Φ⁰ = √(κ² + cos²φ): the rate of the kinematic precession in units of ω (section 2).
  S Phi0_norm() const { return std::sqrt(kappa_ * kappa_ + cphi_ * cphi_); }
  /// The return time of the kinematic trajectory T = 2π/(ωΦ⁰) [s].
  S return_time() const { return 2 * std::numbers::pi_v<S> / (omega_ * Phi0_norm()); }
  S P() const { return P_; }
  S Q() const { return Q_; }
  S R() const { return R_; }
  S S_coef() const { return S_; }
  S cos_phi() const { return cphi_; }
  S sin_phi() const { return sphi_; }

 private:
  CardanParameters par_;
  S P_, Q_, R_, S_, a_, cphi_, sphi_, omega_, Omega_, kappa_, inv_P_;
};

/// Initial conditions (1.3) in the paper's terms: α(0) = α0, β(0) = β0, α̇(0) = ωχ1, β̇(0) = ωχ2.
struct CardanInitial {
  double alpha0 = 0.3;  ///< [rad]
  double beta0 = 0.2;   ///< [rad], |β0| < π/2
  double chi1 = 0;      ///< α̇(0)/ω
  double chi2 = 0;      ///< β̇(0)/ω

  void validate() const {
    detail::require_finite("alpha0", alpha0);
    detail::require_finite("beta0", beta0);
    if (!(std::abs(beta0) < std::numbers::pi / 2))
      throw InvalidParameter("beta0", "|beta0| < pi/2", detail::format_value(beta0));
    detail::require_finite("chi1", chi1);
    detail::require_finite("chi2", chi2);
  }
  /// The "released gyro": χ1 = χ2 = 0.
  static CardanInitial released(double alpha0, double beta0) { return {alpha0, beta0, 0, 0}; }
  /// The "compensating push": χ = χ*, the right side of (1.9) at (α0, β0), which leaves only
  /// O(μ²) nutation.
  template <class S>
  static CardanInitial compensating(const CardanGyro<S>& g, double alpha0, double beta0) {
    CardanInitial c{alpha0, beta0, 0, 0};
    c.validate();
    const S cb = std::cos(S(beta0));
    c.chi1 = static_cast<double>(g.Phi_beta(S(alpha0), S(beta0)) / cb);
    c.chi2 = static_cast<double>(-g.Phi_alpha(S(alpha0), S(beta0)) / cb);
    return c;
  }
  template <class S>
  typename CardanGyro<S>::State state(const CardanGyro<S>& g) const {
    validate();
    return typename CardanGyro<S>::State(S(alpha0), S(beta0), g.omega() * S(chi1), g.omega() * S(chi2));
  }
};

/// The same equations in fast time τ = ωt with μ = ω/Ω, divided by ωΩ — (1.5)–(1.6):
///   μ f α″ + μ f′ α′β′ + (cos β + μ p) β′ + Φ_α + μ Ψ_α = 0
///   μ P β″ − ½ μ f′ α′² − (cos β + μ p) α′ + Φ_β + μ Ψ_β = 0        (′ = d/dτ)
/// State (α, β, α′, β′). As μ → 0 it degenerates to the kinematic equations (1.9).
template <class S = double>
class CardanGyroFastTime {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 4;
  using State = Eigen::Matrix<S, 4, 1>;
  explicit CardanGyroFastTime(const CardanParameters& p) : g_(p), mu_(S(p.omega) / S(p.Omega)) {}
  void rhs(S, const State& x, State& dx) const {
    const S al = x[0], be = x[1], ap = x[2], bp = x[3];
    const S fb = g_.f(be), dfb = g_.df(be), G = std::cos(be) + mu_ * g_.p(al, be);
    dx[0] = ap;
    dx[1] = bp;
    dx[2] = -(mu_ * dfb * ap * bp + G * bp + g_.Phi_alpha(al, be) + mu_ * g_.Psi_alpha(al, be)) / (mu_ * fb);
    dx[3] = (S(0.5) * mu_ * dfb * ap * ap + G * ap - g_.Phi_beta(al, be) - mu_ * g_.Psi_beta(al, be)) / (mu_ * g_.P());
  }
  /// (1.4) divided by ωΩ: μ(f α′² + P β′²) + 2(Φ + μΨ).
  S first_integral(S, const State& x) const {
    return mu_ * (g_.f(x[1]) * x[2] * x[2] + g_.P() * x[3] * x[3]) +
           2 * (g_.Phi(x[0], x[1]) + mu_ * g_.Psi(x[0], x[1]));
  }
  S mu() const { return mu_; }

 private:
  CardanGyro<S> g_;
  S mu_;
};

/// The kinematic trajectory (1.9) in seconds: α̇ = ω Φ_β / cos β, β̇ = −ω Φ_α / cos β, the level line
/// Φ = Φ(α0, β0) along which the rotor axis moves when nutation is absent. State (α, β).
template <class S = double>
class KinematicTrajectory {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<S, 2, 1>;
  explicit KinematicTrajectory(const CardanParameters& p) : g_(p) {}
  void rhs(S, const State& x, State& dx) const {
    const S cb = std::cos(x[1]);
    dx[0] = g_.omega() * g_.Phi_beta(x[0], x[1]) / cb;
    dx[1] = -g_.omega() * g_.Phi_alpha(x[0], x[1]) / cb;
  }
  /// Φ is constant along the kinematic trajectory.
  S first_integral(S, const State& x) const { return g_.Phi(x[0], x[1]); }
  const CardanGyro<S>& gyro() const { return g_; }

 private:
  CardanGyro<S> g_;
};

}  // namespace gyro
