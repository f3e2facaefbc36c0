#pragma once
/// @file
/// The Earth model of the base motion and of the compass's Schuler tuning: the papers' sphere (the default) or
/// the WGS-84 ellipsoid (docs/navigation.md).
///
/// Sphere (Zhbanov 1962): radius R, rate U, gravitational acceleration g, everywhere the same.
/// Ellipsoid of revolution: semi-major axis a, flattening f, e² = f (2 − f), latitude φ geodetic. With
/// W² = 1 − e² sin²φ the principal radii of curvature are
///   meridian M = a (1 − e²) / W³,   normal (prime vertical) N = a / W,
///   dM/dφ = 3 M e² sin φ cos φ / W²,   dN/dφ = N e² sin φ cos φ / W²,
/// and the normal gravity is Somigliana's closed form
///   γ(φ) = (a γ_e cos²φ + b γ_p sin²φ) / √(a² cos²φ + b² sin²φ) = γ_e (1 + k sin²φ) / W,  k = b γ_p / (a γ_e) − 1,
/// b = a (1 − f). The unit normal at (φ, λ) is (cos φ cos λ, cos φ sin λ, sin φ), the sphere's formula, so the
/// base's unit vertical r1 keeps its form; what changes is the transport rate (φ̇ = v_N / M, λ̇ = v_E / (N cos φ))
/// and the compass's Schuler tuning: g/R becomes γ(φ)/R_S(φ) at the base's latitude, with the Schuler radius
/// R_S = √(M N), the Gaussian mean radius of curvature (the compass sees Zhbanov's equations on the osculating
/// sphere; the direction dependence of the curvature, M ≠ N, is kept in the base motion only).
/// WGS-84 (NIMA TR8350.2): a = 6378137 m, f = 1/298.257223563, ω = 7.292115e-5 rad/s,
/// γ_e = 9.7803253359 m/s², γ_p = 9.8321849378 m/s².

#include <cmath>
#include <numbers>

#include "gyro/errors.hpp"

namespace gyro {

/// The principal radii of curvature at a latitude [m] and their latitude derivatives [m/rad].
template <class S>
struct PrincipalRadii {
  S meridian;    ///< M
  S normal;      ///< N (prime vertical)
  S d_meridian;  ///< dM/dφ
  S d_normal;    ///< dN/dφ
};

/// The Earth: a sphere (flattening 0, the default: the papers' R, U, g) or an ellipsoid of revolution
/// (wgs84()). A value type; validated by the models that take it.
struct EarthParameters {
  double radius = 6.371e6;             ///< R [m] (mean radius); of an ellipsoid the semi-major axis a
  double rotation_rate = 7.292115e-5;  ///< U [rad/s] (sidereal)
  double gravity = 9.81;               ///< g [m/s²] at the surface (1.1); of an ellipsoid γ_e, at the equator
  double flattening = 0;               ///< f [1]; 0: the sphere
  double polar_gravity = 0;            ///< γ_p [m/s²], the normal gravity at the poles (ellipsoid only)

  /// The papers' sphere (the defaults).
  static EarthParameters sphere() { return {}; }
  /// The WGS-84 ellipsoid with Somigliana's normal gravity (file comment).
  static EarthParameters wgs84() { return {6378137.0, 7.292115e-5, 9.7803253359, 1 / 298.257223563, 9.8321849378}; }

  bool ellipsoidal() const { return flattening != 0; }
  /// The first eccentricity squared e² = f (2 − f).
  double eccentricity_squared() const { return flattening * (2 - flattening); }

  /// @throws InvalidParameter unless R, U, g are finite and > 0, 0 <= f < 1, and an ellipsoid has γ_p > 0.
  void validate() const {
    detail::require_positive("earth radius", radius);
    detail::require_positive("earth rotation rate", rotation_rate);
    detail::require_positive("gravity", gravity);
    detail::require_non_negative("earth flattening", flattening);
    if (!(flattening < 1)) throw InvalidParameter("earth flattening", "a value < 1", detail::format_value(flattening));
    if (ellipsoidal()) detail::require_positive("polar gravity", polar_gravity);
  }

  /// M, N and their derivatives at the latitude φ [rad] (file comment); the sphere's are R, R, 0, 0.
  template <class S = double>
  PrincipalRadii<S> radii(S latitude) const {
    if (!ellipsoidal()) return {S(radius), S(radius), S(0), S(0)};
    const S e2 = S(eccentricity_squared()), s = std::sin(latitude), c = std::cos(latitude);
    const S W2 = S(1) - e2 * s * s, W = std::sqrt(W2);
    const S N = S(radius) / W, M = S(radius) * (S(1) - e2) / (W2 * W);
    const S k = e2 * s * c / W2;
    return {M, N, S(3) * M * k, N * k};
  }

  /// The normal gravity at the latitude φ [rad] [m/s²]: Somigliana's γ(φ), the sphere's g.
  template <class S = double>
  S normal_gravity(S latitude) const {
    if (!ellipsoidal()) return S(gravity);
    const S s = std::sin(latitude);
    return normal_gravity_at_sin(s);
  }

  /// The Schuler radius R_S = √(M N) at the latitude φ [rad] [m] (the sphere's R).
  template <class S = double>
  S schuler_radius(S latitude) const {
    if (!ellipsoidal()) return S(radius);
    const S e2 = S(eccentricity_squared()), s = std::sin(latitude);
    return S(radius) * std::sqrt(S(1) - e2) / (S(1) - e2 * s * s);  // √(M N) = a √(1 − e²) / W²
  }

  /// The compass's Schuler tuning ν² = γ(φ)/R_S(φ) [1/s²] at the unit vertical whose Earth-axis component is
  /// sin φ (r1·ẑ; the sphere's g/R, computed as before).
  template <class S = double>
  S schuler_rate_squared_at_sin(S sin_latitude) const {
    if (!ellipsoidal()) return S(gravity / radius);
    const S e2 = S(eccentricity_squared()), W2 = S(1) - e2 * sin_latitude * sin_latitude;
    return normal_gravity_at_sin(sin_latitude) * W2 / (S(radius) * std::sqrt(S(1) - e2));
  }

  /// The Schuler period 2π √(R_S/γ) at the latitude φ [rad] [s] (the sphere's 2π √(R/g), (3.8)).
  double schuler_period(double latitude) const {
    return 2 * std::numbers::pi / std::sqrt(schuler_rate_squared_at_sin(std::sin(latitude)));
  }

 private:
  template <class S>
  S normal_gravity_at_sin(S s) const {
    const S e2 = S(eccentricity_squared()), b_over_a = S(1) - S(flattening);
    const S k = b_over_a * S(polar_gravity) / S(gravity) - S(1);
    return S(gravity) * (S(1) + k * s * s) / std::sqrt(S(1) - e2 * s * s);
  }
};

}  // namespace gyro
