#pragma once
/// @file
/// The marked-point averaging driver (seed 000, section 5): follow only the marked points of the first
/// kind and step over the nutation loops.
///
/// At a first-kind marked point the state is fixed by the position alone: the velocity is tangent to
/// the level line of F and its size follows from the energy (1.4) — the rates (4.1). So the first-kind
/// points form the orbit x_{k+1} = Π(x_k) of a near-identity map of the plane (α, β), with the time
/// t_{k+1} = t_k + τ(x_k). Both methods below evaluate Π by short micro-integrations of the full
/// equations (any driver of the common interface, marked points located by its root finding):
///
/// - `Macro::paper`: the paper's method. Integrate M nutation cycles from a first-kind point, fit the
///   mean drift velocity (r, s) of the first-kind points by least squares, extrapolate over
///   t1 = N nutation periods, accept the new point if it lies in G_ω⁺ (K > 0), else halve t1. Euler's
///   method in time: its error grows with t1.
/// - `Macro::adaptive`: the orbit is the time-k flow of a smooth vector field G(α, β) (dα/dk, dβ/dk,
///   dt/dk) with G = log Π. G is estimated from M + 1 consecutive first-kind points by the derivative
///   at k = 0 of their least-squares polynomial of degree q (error O(ε^{q+1}), ε the drift per cycle),
///   and the flow in k is integrated by gyro's DOP853 driver with step-size control from its error
///   estimate (the user gives `macro_tol`); a stage outside G_ω⁺ returns NaN, which makes the driver
///   reject and shrink the step — the "halve" of the paper done by the controller.
/// Near t_end both methods hand over to a direct integration, so the final first-kind point is a real one.
///
/// Checkpoints (adaptive method): after each accepted macro step `on_checkpoint` gets the driver's complete state
/// (the macro integrator's save(), the branch reference of α, the result so far); a run given it as `resume_from`
/// recomputes the short start (the first marked point, the return section: the same numbers), restores the state
/// and continues with the very macro steps the saving run took next, bit for bit.

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/detail/saved_state.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro {

/// The macro method of marked_point_average: the paper's extrapolation over t1, or an adaptive DOP853 step of
/// the macro flow.
enum class AveragingMacro { paper, adaptive };
/// The coordinates of the macro step (see BasicAveragingOptions::chart).
enum class AveragingChart { kinematic, angles };

/// A point of the marked trajectory of the first kind, with the rates (4.1) set there.
struct MacroPoint {
  double t, alpha, beta, alpha_dot, beta_dot;
};

/// Options of marked_point_average, for a micro-integrator whose options type is `Micro` (any driver of the
/// common `integrate` interface; only the one named is compiled). Defaults in brackets.
template <class Micro = Dop853Options>
struct BasicAveragingOptions {
  using Macro = AveragingMacro;
  Macro macro = Macro::adaptive;  ///< [adaptive]
  int micro_cycles = 3;           ///< M: first-kind points after the start in each micro-integration [3]
  double t1_periods = 150;        ///< paper: extrapolation span t1 in nutation periods [150]
  double macro_tol = 1e-8;        ///< adaptive: tolerance of the macro flow in (α, β) [rad] [1e-8]
  int fit_degree = 3;             ///< adaptive: degree q of the least-squares fit (< M + 1) [3]
  /// coordinates of the macro step (both methods). `kinematic`: (Φ, ψ), Φ's level and the phase ψ along
  /// the kinematic trajectory (1.9), in which the marked trajectory is nearly a straight line at uniform
  /// speed, so the stages of a long macro step stay close to it; `angles`: (α, β) [kinematic]
  using Chart = AveragingChart;
  Chart chart = Chart::kinematic;
  /// The micro-integrator [DOP853, whose dense output locates the marked points to round-off; rtol = atol = 1e-13]
  Micro micro = default_micro();
  long max_macro_steps = 1'000'000;       ///< [1e6]
  int max_halvings = 30;                  ///< paper: halvings of t1 before giving up [30]
  double handover_periods = 3;            ///< direct integration over the last this-many nutation periods [3]
  /// When the method's premise fails (no marked points because the nutation is below resolution, or a
  /// macro step that keeps failing), integrate directly and say so in AveragingResult::fallback [true]
  bool fallback_to_direct = true;
  /// Called with each point of the marked trajectory as it is appended to AveragingResult::macro_points, so a
  /// caller can stream them (and keep them when an exception, e.g. an interrupt, ends the run early) [none]
  std::function<void(const MacroPoint&)> on_macro_point;
  /// Adaptive method: called after each accepted macro step, once its point went to on_macro_point, with the
  /// driver's complete state then (see the file comment) [none]
  std::function<void(std::vector<unsigned char>)> on_checkpoint;
  /// Adaptive method: a state on_checkpoint gave, for the same gyro, start, t_end and options: the run continues
  /// from there (the points up to it are not reported again) [empty: a fresh run]
  std::vector<unsigned char> resume_from;

  /// rtol = atol of the default micro-integrator: the marked points drift by ~μ × the nutation amplitude
  /// per cycle, and the drift is fitted from a few cycles, so the micro-integrations must be much tighter
  /// than a direct run's usual tolerance (at rtol 1e-10 the Earth day's macro steps fail on the noise).
  static constexpr double kMicroTolerance = 1e-13;
  static Micro default_micro() {
    Micro o;
    o.tolerances.rtol = kMicroTolerance;
    o.tolerances.atol = kMicroTolerance;
    return o;
  }
  void validate() const {
    if (micro_cycles < 2 || micro_cycles > 100)
      throw InvalidParameter("micro-cycles", "an integer in 2..100", std::to_string(micro_cycles));
    detail::require_positive("t1-periods", t1_periods);
    detail::require_positive("macro-tol", macro_tol);
    if (fit_degree < 1 || fit_degree > micro_cycles)
      throw InvalidParameter("fit_degree", "1..micro-cycles", std::to_string(fit_degree));
    detail::require_positive("handover_periods", handover_periods);
    if ((on_checkpoint || !resume_from.empty()) && macro != Macro::adaptive)
      throw InvalidParameter("macro", "adaptive with checkpoints (the paper's method has none)", "paper");
  }
};

/// The averaging options of the default micro-integrator, DOP853.
using AveragingOptions = BasicAveragingOptions<>;

struct AveragingResult {
  /// the marked trajectory of the first kind (macro steps); after a fallback in mid-run, the points before it;
  /// in a resumed run, the checkpoint's last point and those after it
  std::vector<MacroPoint> macro_points;
  std::vector<MarkedPoint<double>> first_kind;   ///< first-kind points met in direct/micro integrations
  std::vector<MarkedPoint<double>> second_kind;  ///< second-kind points met in direct/micro integrations
  MarkedPoint<double> final_point{};             ///< the last first-kind point at or before t_end
  double strip_width = 0;             ///< largest distance from a first-kind point to the next second-kind one [rad]
  std::optional<double> return_time;  ///< t_N: the marked trajectory's first complete return [s]
  long macro_steps = 0, rejected_macro_steps = 0;
  long micro_cycles = 0;      ///< nutation cycles integrated (micro + direct parts)
  double skipped_cycles = 0;  ///< nutation cycles stepped over
  double wall_seconds = 0;
  std::string fallback;  ///< empty, or why (part of) the run was integrated directly
};

namespace detail {

/// What micro-integrations add to an AveragingResult besides their marked points: the nutation cycles
/// integrated and the strip width seen.
struct MicroTally {
  long cycles = 0;
  double strip_width = 0;
  void add_to(AveragingResult& res) const {
    res.micro_cycles += cycles;
    res.strip_width = std::max(res.strip_width, strip_width);
  }
};

/// Everything the two macro methods share: the reconstruction (4.1) and the micro-integration. Holds no
/// result: each micro-integration reports into the tally (and the marked-point lists) it is given.
template <class Options>
class MarkedPointStepper {
 public:
  using State = CardanGyro<double>::State;

  MarkedPointStepper(const CardanGyro<double>& g, const CardanInitial& ic, const Options& opt)
      : g_(g), ic_(ic), opt_(opt), events_(marked_point_events(g)) {}

  /// The state at a first-kind marked point at (α, β): rates (4.1). NaN rates outside G_ω⁺ (K ≤ 0).
  State state_at(double al, double be) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (!(std::abs(be) < std::numbers::pi / 2) || !(energy_function_K(g_, ic_, al, be) > 0))
      return State(al, be, nan, nan);
    const auto r = marked_point_rates(g_, ic_, al, be);
    return State(al, be, r[0], r[1]);
  }

  double period_at(double be) const { return 2 * std::numbers::pi / std::abs(g_.nutation_frequency(be)); }

  /// Integrates from a first-kind point (t0, x0) until `count` further first-kind points (or t_stop); adds
  /// the cycles and the strip width to `tally` and, with `record`, every marked point to its lists. Returns
  /// the first-kind points including the start.
  std::vector<MarkedPoint<double>> micro(double t0, const State& x0, int count, double t_stop, MicroTally& tally,
                                         AveragingResult* record = nullptr) const {
    std::vector<MarkedPoint<double>> pts{{t0, x0[0], x0[1], x0[2], x0[3], MarkKind::first, g_.F(x0[0], x0[1])}};
    const double T = period_at(x0[1]);
    const double t_end = std::min(t_stop, t0 + (count + 2) * 1.5 * T);
    std::size_t last_first = 0;  // index: pts may reallocate
    double width = 0;
    auto obs =
        observe([](double, const State&) {},
                [&](const Event<double, 4>& e) {
                  const auto m = to_marked_point(g_, e);
                  if (m.t - t0 < 0.25 * T) return true;  // the start itself, seen again by round-off
                  if (m.kind == MarkKind::first) {
                    pts.push_back(m);
                    last_first = pts.size() - 1;
                    if (record) record->first_kind.push_back(m);
                    return static_cast<int>(pts.size()) <= count;
                  }
                  width = std::max(width, std::hypot(m.alpha - pts[last_first].alpha, m.beta - pts[last_first].beta));
                  if (record) record->second_kind.push_back(m);
                  return true;
                });
    const auto r = integrate(events_, t0, x0, t_end, obs, opt_.micro);
    tally.cycles += static_cast<long>(pts.size()) - 1;
    tally.strip_width = std::max(tally.strip_width, width);
    (void)r;
    return pts;
  }

  /// True when the first-kind points come once per nutation cycle: each interval within 25 % of the local
  /// period 2π/A. Round-off crossings of dF/dt (nutation below resolution) fail this test.
  bool regular(const std::vector<MarkedPoint<double>>& pts) const {
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const double T = period_at(pts[k - 1].beta), dt = pts[k].t - pts[k - 1].t;
      if (!(std::abs(dt / T - 1) < 0.25)) return false;
    }
    return pts.size() > 1;
  }
  const CardanGyro<double>& gyro() const { return g_; }
  const CardanInitial& initial() const { return ic_; }

 private:
  const CardanGyro<double>& g_;
  CardanInitial ic_;
  const Options& opt_;
  decltype(marked_point_events(std::declval<const CardanGyro<double>&>())) events_;
};

/// Least-squares polynomial of degree q through (k, y_k), k = 0..n−1: its derivative at k = 0.
inline double fitted_slope_at_zero(const std::vector<double>& y, int q) {
  const int n = static_cast<int>(y.size());
  Eigen::MatrixXd V(n, q + 1);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    double p = 1;
    for (int j = 0; j <= q; ++j, p *= k) V(k, j) = p;
    b[k] = y[static_cast<std::size_t>(k)];
  }
  const Eigen::VectorXd c = V.colPivHouseholderQr().solve(b);
  return c[1];
}

/// Coordinates of the macro flow. `kinematic`: (Φ, ψ) with
///   U = (Φ⁰² sin β − κΦ)/(cos φ √(Φ⁰² − Φ²)) = sin ψ,   V = −Φ⁰ sin α cos β/√(Φ⁰² − Φ²) = cos ψ,
/// the closed form of section 2 (U² + V² = 1): along the kinematic trajectory Φ is constant and ψ turns
/// uniformly, one turn per return time T. `angles`: (α, β) themselves.
class MarkedPointChart {
 public:
  MarkedPointChart(const CardanGyro<double>& g, AveragingChart kind) : g_(g), kind_(kind) {}
  bool kinematic() const { return kind_ == AveragingChart::kinematic; }

  Eigen::Vector2d to_chart(double al, double be) const {
    if (!kinematic()) return {al, be};
    const double N = g_.Phi0_norm(), Phi = g_.Phi(al, be), D = std::sqrt(N * N - Phi * Phi);
    const double U = (N * N * std::sin(be) - g_.kappa() * Phi) / (g_.cos_phi() * D);
    const double V = -N * std::sin(al) * std::cos(be) / D;
    return {Phi, std::atan2(U, V)};
  }
  /// (α, β) from chart coordinates; α is taken on the branch nearest `alpha_ref`. NaN off the chart.
  Eigen::Vector2d from_chart(const Eigen::Vector2d& c, double alpha_ref) const {
    Eigen::Vector2d p = from_chart(c);
    if (kinematic()) p[0] += 2 * std::numbers::pi * std::round((alpha_ref - p[0]) / (2 * std::numbers::pi));
    return p;
  }
  /// (α, β) from chart coordinates with α in [−π, π] (the kinematic chart gives α mod 2π). NaN off the chart.
  Eigen::Vector2d from_chart(const Eigen::Vector2d& c) const {
    if (!kinematic()) return c;
    const double N = g_.Phi0_norm(), Phi = c[0], D2 = N * N - Phi * Phi;
    if (!(D2 > 0)) return {NAN, NAN};
    const double D = std::sqrt(D2), sb = (g_.kappa() * Phi + g_.cos_phi() * D * std::sin(c[1])) / (N * N);
    if (!(std::abs(sb) < 1)) return {NAN, NAN};
    const double be = std::asin(sb), cb = std::cos(be);
    const double sa = -std::cos(c[1]) * D / (N * cb), ca = (g_.kappa() * sb - Phi) / (g_.cos_phi() * cb);
    return {std::atan2(sa, ca), be};
  }
  /// The second chart coordinate of a sequence, unwrapped (ψ is an angle) relative to `reference`.
  static double unwrap(double value, double reference) {
    return value + 2 * std::numbers::pi * std::round((reference - value) / (2 * std::numbers::pi));
  }

 private:
  const CardanGyro<double>& g_;
  AveragingChart kind_;
};

/// The macro derivative G(c1, c2, t) = (dc1/dk, dc2/dk, dt/dk) at a first-kind point in chart coordinates,
/// from a micro-integration over opt.micro_cycles nutation cycles (its cycles and strip width go to `tally`).
/// NaN off the chart, outside G_ω⁺, or where the marked points are irregular.
///
/// α is reconstructed on the branch nearest `alpha_ref`. Everything here is 2π-periodic in α, so the branch
/// changes G by round-off only; but that round-off must be continuous along a macro step: with one fixed
/// branch (the principal one, say) the stages of a step across its cut α = ±π mix branches, G jumps by
/// round-off there, and at tight macro tolerances the controller fails on the jump as on a discontinuity
/// (Earth day, 13 macro tolerances in 1e-10 ... 3e-8: with the principal branch 6 runs failed, 4 of them where
/// α crosses −π; with a reference that follows the trajectory 2). So the driver keeps alpha_ref at the last
/// accepted point's α.
template <class Options>
Eigen::Vector3d macro_derivative(const MarkedPointStepper<Options>& st, const MarkedPointChart& chart,
                                 const Options& opt, const Eigen::Vector3d& y, double alpha_ref, MicroTally& tally) {
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector2d p = chart.from_chart(y.head<2>(), alpha_ref);
  const auto x = p.allFinite() ? st.state_at(p[0], p[1]) : MarkedPointStepper<Options>::State::Constant(NAN);
  if (!x.allFinite()) return nan;  // off the chart or outside G_ω⁺: the driver rejects the step and shrinks it
  const auto pts = st.micro(0.0, x, opt.micro_cycles, std::numeric_limits<double>::infinity(), tally);
  if (static_cast<int>(pts.size()) < opt.micro_cycles + 1 || !st.regular(pts)) return nan;
  std::vector<double> c1, c2, t;
  double previous = y[1];
  for (const auto& q : pts) {
    const Eigen::Vector2d c = chart.to_chart(q.alpha, q.beta);
    previous = MarkedPointChart::unwrap(c[1], previous);
    c1.push_back(c[0]), c2.push_back(previous), t.push_back(q.t);
  }
  return {fitted_slope_at_zero(c1, opt.fit_degree), fitted_slope_at_zero(c2, opt.fit_degree),
          fitted_slope_at_zero(t, opt.fit_degree)};
}

/// The macro flow in k for DOP853: state (c1, c2, t) in chart coordinates, G = macro_derivative.
/// Its one input, the branch reference of α, leaves the right-hand side the same function of the state (it
/// only picks the branch the round-off follows, see macro_derivative): the driver sets it between steps, and
/// the integrator needs no restart for it (its derivative at the step's end and its dense output stay valid).
template <class Options>
class MarkedPointFlow {
 public:
  using Scalar = double;
  static constexpr int kStateSize = 3;
  using State = Eigen::Matrix<double, 3, 1>;
  static constexpr int kEventCount = 2;        // t − t_handover (terminal), the return section (complete return)
  static constexpr bool kExpensiveRhs = true;  // each evaluation is a micro-integration: do not inline it

  /// `section`: (c_r, v): the return is the rising zero of (c − c_r)·v in chart coordinates.
  MarkedPointFlow(const MarkedPointStepper<Options>& st, const MarkedPointChart& chart, const Options& opt,
                  double t_handover, Eigen::Vector4d section, double alpha_ref)
      : st_(st), chart_(chart), opt_(opt), t_handover_(t_handover), section_(section), alpha_ref_(alpha_ref) {}

  void rhs(double, const State& y, State& dy) const {
    dy = macro_derivative(st_, chart_, opt_, y, alpha_ref_, tally_);
  }
  void events(double, const State& y, Eigen::Matrix<double, 2, 1>& g) const {
    g << y[2] - t_handover_, (y[0] - section_[0]) * section_[2] + (y[1] - section_[1]) * section_[3];
  }
  int event_direction(int) const { return +1; }
  /// The branch reference of α (see above): the driver moves it to each accepted point, between steps.
  void set_alpha_reference(double a) { alpha_ref_ = a; }
  /// The cycles and strip width of the micro-integrations the right-hand side ran so far.
  const MicroTally& tally() const { return tally_; }
  /// A resumed run's tally so far (checkpoints).
  void set_tally(const MicroTally& t) { tally_ = t; }

 private:
  const MarkedPointStepper<Options>& st_;
  const MarkedPointChart& chart_;
  const Options& opt_;
  double t_handover_;
  Eigen::Vector4d section_;
  double alpha_ref_;
  // Statistics, not state: every rhs evaluation is a micro-integration, whose cycles and strip width the
  // result reports. They are counted here, in the flow that ran them (the rhs is const for the integrator;
  // nothing it computes depends on them), and added to the result when the run ends.
  mutable MicroTally tally_;
};

/// Adds a flow's tally to the result when the scope ends, normally or by an exception (a macro run that fails
/// still reports the strip width it saw, as the direct fallback keeps it).
template <class Flow>
struct AddTallyOnExit {
  const Flow& flow;
  AveragingResult& res;
  AddTallyOnExit(const Flow& f, AveragingResult& r) : flow(f), res(r) {}
  AddTallyOnExit(const AddTallyOnExit&) = delete;
  AddTallyOnExit& operator=(const AddTallyOnExit&) = delete;
  ~AddTallyOnExit() { flow.tally().add_to(res); }
};

/// The adaptive driver's state between two macro steps, as bytes (the integrators' format,
/// gyro/ode/detail/saved_state.hpp).
struct AveragingCheckpoint {
  static constexpr char kMagic[8] = {'g', 'y', 'r', 'o', 'A', 'V', 'G', '1'};
  std::vector<unsigned char> macro;  ///< the macro integrator's save()
  double alpha_ref = 0;
  MicroTally flow_tally;
  long micro_cycles = 0;
  double strip_width = 0;
  std::optional<double> return_time;
  std::vector<MarkedPoint<double>> first_kind, second_kind;
  std::vector<MacroPoint> macro_points;  ///< the last one only (the points are the caller's, on_macro_point)

  std::vector<unsigned char> bytes() const {
    SavedStateWriter w;
    w.raw(kMagic, sizeof kMagic);
    const auto vec = [&](const auto& v) {
      w.put(static_cast<std::uint64_t>(v.size()));
      w.raw(v.data(), v.size() * sizeof(v[0]));
    };
    vec(macro);
    w.put(alpha_ref), w.put(flow_tally), w.put(micro_cycles), w.put(strip_width);
    w.put(static_cast<double>(return_time.has_value())), w.put(return_time.value_or(0.0));
    vec(first_kind), vec(second_kind), vec(macro_points);
    return w.take();
  }
  /// @throws InvalidParameter for bytes that bytes() did not write.
  static AveragingCheckpoint from(const std::vector<unsigned char>& b) {
    SavedStateReader r(b);
    const auto vec = [&](auto& v) {
      std::uint64_t n = 0;
      r.get(n);
      if (n > r.left() / sizeof(v[0])) throw InvalidParameter("saved state", "an averaging checkpoint", "a truncated buffer");
      v.resize(static_cast<std::size_t>(n));
      r.raw(v.data(), v.size() * sizeof(v[0]));
    };
    char magic[sizeof kMagic];
    r.raw(magic, sizeof magic);
    if (std::memcmp(magic, kMagic, sizeof magic) != 0)
      throw InvalidParameter("saved state", "an averaging checkpoint", "other bytes");
    AveragingCheckpoint c;
    vec(c.macro);
    r.get(c.alpha_ref), r.get(c.flow_tally), r.get(c.micro_cycles), r.get(c.strip_width);
    double has_return = 0, return_time = 0;
    r.get(has_return), r.get(return_time);
    if (has_return != 0) c.return_time = return_time;
    vec(c.first_kind), vec(c.second_kind), vec(c.macro_points);
    r.finish();
    return c;
  }
};

}  // namespace detail

/// Follows the first-kind marked points of the Cardan gyro from `ic` to t_end (see the file comment).
/// @throws InvalidParameter for bad options, an end time before the first marked point, or a start
///         whose first marked point lies outside G_ω⁺.
/// @throws SolverError when the macro step keeps failing (the controller's step underflows).
template <class Micro = Dop853Options>
AveragingResult marked_point_average(const CardanGyro<double>& g, const CardanInitial& ic, double t_end,
                                     const BasicAveragingOptions<Micro>& opt = {}) {
  using Options = BasicAveragingOptions<Micro>;
  opt.validate();
  ic.validate();
  detail::require_positive("t-end", t_end);
  const auto clock0 = std::chrono::steady_clock::now();
  AveragingResult res;
  // resuming: the state to continue from; the start is recomputed (the same numbers), its points not reported again
  std::optional<detail::AveragingCheckpoint> resume;
  if (!opt.resume_from.empty()) resume = detail::AveragingCheckpoint::from(opt.resume_from);
  const auto append = [&](const MacroPoint& m) {
    res.macro_points.push_back(m);
    if (opt.on_macro_point && !resume) opt.on_macro_point(m);
  };
  const detail::MarkedPointStepper<Options> st(g, ic, opt);
  // a micro-integration of the driver's own: its cycles and strip width count, its marked points with `record`
  const auto micro = [&](double t0, const CardanGyro<double>::State& x, double t_stop, bool record) {
    detail::MicroTally tally;
    auto pts = st.micro(t0, x, opt.micro_cycles, t_stop, tally, record ? &res : nullptr);
    tally.add_to(res);
    return pts;
  };

  // 1. the first first-kind marked point, by integrating the full equations from the initial conditions
  const auto x0 = ic.state(g);
  std::optional<MarkedPoint<double>> first;
  {
    const double T = st.period_at(ic.beta0);
    auto obs = observe([](double, const CardanGyro<double>::State&) {},
                       [&](const Event<double, 4>& e) {
                         const auto m = to_marked_point(g, e);
                         (m.kind == MarkKind::first ? res.first_kind : res.second_kind).push_back(m);
                         if (m.kind == MarkKind::first) first = m;
                         return m.kind != MarkKind::first;
                       });
    integrate(marked_point_events(g), 0.0, x0, std::min(t_end, 3 * T), obs, opt.micro);
  }
  const auto direct = [&](double t0, const CardanGyro<double>::State& x, std::string reason) {
    if (resume) throw InvalidParameter("saved state", "a checkpoint of this run", "one its macro steps never reach");
    // the direct part: from (t0, x) to t_end, recording marked points; the last first-kind one is final
    if (!reason.empty()) res.fallback = std::move(reason);
    res.final_point = {t0, x[0], x[1], x[2], x[3], MarkKind::first, g.F(x[0], x[1])};
    const double T = st.period_at(x[1]);
    auto obs = observe([](double, const CardanGyro<double>::State&) {},
                       [&](const Event<double, 4>& e) {
                         const auto m = to_marked_point(g, e);
                         if (m.t - t0 < 0.25 * T) return true;
                         (m.kind == MarkKind::first ? res.first_kind : res.second_kind).push_back(m);
                         if (m.kind == MarkKind::first) {
                           res.final_point = m;
                           ++res.micro_cycles;
                         }
                         return true;
                       });
    if (t0 < t_end) integrate(marked_point_events(g), t0, x, t_end, obs, opt.micro);
    res.skipped_cycles = std::max(0.0, t_end / st.period_at(ic.beta0) - static_cast<double>(res.micro_cycles));
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
    return res;
  };
  if (!first) {
    if (t_end < 3 * st.period_at(ic.beta0))
      throw InvalidParameter("t-end", "an end time after the first marked point of the first kind",
                             detail::format_value(t_end) + " s (no first-kind point found before it)");
    res.first_kind.clear(), res.second_kind.clear();
    return direct(0.0, x0,
                  "no first-kind marked point within 3 nutation periods (the nutation is below "
                  "resolution, e.g. after the compensating push): integrated directly");
  }
  res.micro_cycles = 1;
  // at a marked point the exact state and the reconstruction (4.1) agree: the start of the macro flow
  const auto x_first = st.state_at(first->alpha, first->beta);
  if (!x_first.allFinite())
    throw InvalidParameter("alpha0/beta0", "a start whose first marked point lies in G_omega+ (K > 0)", "K <= 0 there");
  // the premise: one first-kind point per nutation cycle. It fails when the nutation is O(μ²) (e.g. after
  // the compensating push), where the slow modulation of F competes with the nutation.
  if (!st.regular(micro(first->t, x_first, t_end, false))) {
    res.first_kind.clear(), res.second_kind.clear();
    res.micro_cycles = 0;
    return direct(0.0, x0,
                  "the first-kind marked points do not come once per nutation cycle (the nutation "
                  "is too small to step over, e.g. after the compensating push): integrated directly");
  }

  append({first->t, first->alpha, first->beta, x_first[2], x_first[3]});
  const bool open = level_line_is_open(g, g.Phi(ic.alpha0, ic.beta0));
  double t = first->t, al = first->alpha, be = first->beta;
  const double t_handover = t_end - opt.handover_periods * st.period_at(be);

  try {
    if (opt.macro == AveragingOptions::Macro::paper) {
      // In (α, β) (Chart::angles) this is the paper's method to the letter; in the kinematic coordinates
      // (Φ, ψ) of section 2 the marked trajectory is nearly straight, so the same Euler step stays in G_ω⁺.
      const detail::MarkedPointChart chart(g, opt.chart);
      double t1 = opt.t1_periods * st.period_at(be);
      const Eigen::Vector2d c_start = chart.to_chart(al, be);
      Eigen::Vector4d section = Eigen::Vector4d::Zero();
      bool have_section = false;
      Eigen::Vector2d c_now = c_start;
      while (t < t_handover) {
        if (res.macro_steps + res.rejected_macro_steps >= opt.max_macro_steps)
          throw SolverError("marked_point_average", "too many macro steps", t);
        const auto pts = micro(t, st.state_at(al, be), t_end, true);
        if (static_cast<int>(pts.size()) < opt.micro_cycles + 1) break;  // near the end: hand over
        if (!st.regular(pts))
          throw SolverError("marked_point_average", "irregular marked points (nutation below resolution)", t);
        // least-squares lines through the first-kind points against their index k: c = ĉ + r_k (k − k̄),
        // t = t̂ + τ̄ (k − k̄); r_k/τ̄ is the paper's mean drift velocity (r, s) when c = (α, β).
        // Extrapolating over a whole number n of mean periods keeps the new point a first-kind point of the
        // same trajectory (t1 = n τ̄), so the final point can be compared with a direct run's.
        const double n = static_cast<double>(pts.size()), kbar = (n - 1) / 2;
        std::vector<Eigen::Vector2d> cs;
        double previous = c_now[1];
        for (const auto& q : pts) {
          Eigen::Vector2d c = chart.to_chart(q.alpha, q.beta);
          if (chart.kinematic()) c[1] = previous = detail::MarkedPointChart::unwrap(c[1], previous);
          cs.push_back(c);
        }
        Eigen::Vector2d cm = Eigen::Vector2d::Zero();
        double tm = 0;
        for (std::size_t k = 0; k < pts.size(); ++k) cm += cs[k], tm += pts[k].t;
        cm /= n, tm /= n;
        double skk = 0, skt = 0;
        Eigen::Vector2d skc = Eigen::Vector2d::Zero();
        for (std::size_t k = 0; k < pts.size(); ++k) {
          const double dk = static_cast<double>(k) - kbar;
          skk += dk * dk, skc += dk * (cs[k] - cm), skt += dk * (pts[k].t - tm);
        }
        const Eigen::Vector2d rk = skc / skk;
        const double tau = skt / skk;
        const double t_last = pts.back().t, k_last = n - 1;
        double cycles = std::floor(std::min(t1, t_handover - t_last) / tau);
        if (cycles < 1) break;  // near the end: hand over
        int halvings = 0;
        Eigen::Vector2d c_new, p_new;
        double step = 0;
        while (true) {
          c_new = cm + rk * (k_last + cycles - kbar);
          p_new = chart.from_chart(c_new, al);
          step = tm + tau * (k_last + cycles - kbar) - t_last;
          if (p_new.allFinite() && st.state_at(p_new[0], p_new[1]).allFinite()) break;  // in G_ω⁺
          if (++halvings > opt.max_halvings || cycles < 2)
            throw SolverError("marked_point_average", "the extrapolated point stays outside G_omega+ (K <= 0)", t_last,
                              "t1 halved " + std::to_string(halvings) + " times");
          cycles = std::floor(cycles / 2);
          ++res.rejected_macro_steps;
        }
        // complete return: one turn of ψ in (Φ, ψ); in (α, β) the rising crossing of the line through the
        // start across the initial drift (shifted by 2π in α on an open line)
        if (!have_section) {
          const double dir = (chart.kinematic() ? rk[1] : rk[0]) > 0 ? 1 : -1;
          section = chart.kinematic() ? Eigen::Vector4d(c_start[0], c_start[1] + 2 * std::numbers::pi * dir, 0, dir)
                                      : Eigen::Vector4d(c_start[0] + (open ? 2 * std::numbers::pi * dir : 0.0),
                                                        c_start[1], rk[0], rk[1]);
          have_section = true;
        }
        const auto side = [&](const Eigen::Vector2d& c) {
          return (c[0] - section[0]) * section[2] + (c[1] - section[1]) * section[3];
        };
        if (!res.return_time && t - res.macro_points.front().t > 0.25 * g.return_time() && side(c_now) < 0 &&
            side(c_new) >= 0)
          res.return_time = t + (t_last + step - t) * (-side(c_now)) / (side(c_new) - side(c_now));
        t = t_last + step, al = p_new[0], be = p_new[1], c_now = c_new;
        const auto x = st.state_at(al, be);
        append({t, al, be, x[2], x[3]});
        ++res.macro_steps;
        t1 = std::max(step, opt.t1_periods * st.period_at(be));
      }
    } else {
      using Flow = detail::MarkedPointFlow<Options>;
      const detail::MarkedPointChart chart(g, opt.chart);
      const Eigen::Vector2d c0 = chart.to_chart(al, be);
      const Eigen::Vector3d y0(c0[0], c0[1], t);
      Eigen::Vector4d section;
      {  // the return section, across the initial drift: in (Φ, ψ) one turn of ψ; in (α, β) the line
         // through the start (shifted by 2π in α on an open line)
        detail::MicroTally tally;
        const Eigen::Vector3d dy = detail::macro_derivative(st, chart, opt, y0, al, tally);
        tally.add_to(res);
        if (!dy.allFinite())
          throw SolverError("marked_point_average", "no macro derivative at the first marked point", t);
        if (chart.kinematic()) {
          const double dir = dy[1] > 0 ? 1 : -1;
          section = Eigen::Vector4d(c0[0], c0[1] + 2 * std::numbers::pi * dir, 0, dir);
        } else {
          const double shift = open ? 2 * std::numbers::pi * (dy[0] > 0 ? 1 : -1) : 0.0;
          section = Eigen::Vector4d(al + shift, be, dy[0], dy[1]);
        }
      }
      if (t < t_handover) {
        Dop853Options mo;
        mo.tolerances.rtol = opt.macro_tol;
        mo.tolerances.atol = opt.macro_tol;
        mo.max_steps = opt.max_macro_steps;
        mo.event_subdivisions = 1;  // the macro flow is slow: one sign check per step suffices
        // k is bounded by the number of cycles left; the handover event stops it first
        const double k_max = 2 * (t_end - t) / st.period_at(be) + 10;
        Flow flow(st, chart, opt, t_handover, section, al);
        const detail::AddTallyOnExit<Flow> count_flow(flow, res);
        // the flow outlives the integrator, which uses it in place
        Dop853Integrator<Flow> in(std::shared_ptr<const Flow>(std::shared_ptr<const Flow>(), &flow), mo);
        in.reset(0.0, y0);
        in.set_stop_time(k_max);
        // a macro point per accepted step, α on the branch of the previous one (α winds on an open line);
        // the flow's branch reference follows, set here between two steps
        double alpha_ref = al;
        const auto macro_point = [&](const Eigen::Vector3d& y) {
          const Eigen::Vector2d p = chart.from_chart(y.head<2>(), alpha_ref);
          alpha_ref = p[0];
          flow.set_alpha_reference(alpha_ref);
          const auto x = st.state_at(p[0], p[1]);
          append({y[2], p[0], p[1], x[2], x[3]});
        };
        flow.set_alpha_reference(alpha_ref);  // y0 is the first marked point, already appended
        if (resume) {
          in.restore(resume->macro);
          alpha_ref = resume->alpha_ref;
          flow.set_alpha_reference(alpha_ref);
          flow.set_tally(resume->flow_tally);
          res.micro_cycles = resume->micro_cycles, res.strip_width = resume->strip_width;
          res.return_time = resume->return_time;
          res.first_kind = resume->first_kind, res.second_kind = resume->second_kind;
          res.macro_points = resume->macro_points;
          resume.reset();  // from here on, points are reported
        }
        double k = k_max;  // where the flow stops: the handover event, else k_max
        Eigen::Vector3d y = y0;
        bool handover = false;
        while (!handover && in.step()) {
          for (const auto& e : in.events()) {
            if (e.index == 0) {  // handover
              k = e.t, y = e.x, handover = true;
              break;
            }
            if (!res.return_time && e.x[2] - first->t > 0.25 * g.return_time()) res.return_time = e.x[2];
          }
          if (!handover) {
            macro_point(in.state());
            if (opt.on_checkpoint)
              opt.on_checkpoint(detail::AveragingCheckpoint{in.save(), alpha_ref, flow.tally(), res.micro_cycles,
                                                            res.strip_width, res.return_time, res.first_kind,
                                                            res.second_kind, {res.macro_points.back()}}
                                    .bytes());
          }
        }
        if (!handover) k = in.time(), y = in.state();
        res.macro_steps = in.stats().steps;
        res.rejected_macro_steps = in.stats().error_test_failures;
        // the handover time falls between two first-kind points: finish the flow at the next whole k, so
        // the direct part continues from a marked point of the same trajectory
        const double k_int = std::ceil(k);
        if (k_int > k) {
          const Flow tail(st, chart, opt, std::numeric_limits<double>::infinity(), Eigen::Vector4d::Zero(),
                          chart.from_chart(y.head<2>(), alpha_ref)[0]);
          const detail::AddTallyOnExit<Flow> count_tail(tail, res);
          const auto r2 = integrate_dop853(tail, k, y, k_int, NoObserver{}, mo);
          y = r2.x;
          res.macro_steps += r2.stats.steps;
        }
        const Eigen::Vector2d p = chart.from_chart(y.head<2>(), alpha_ref);
        al = p[0], be = p[1], t = y[2];
        append({t, al, be, st.state_at(al, be)[2], st.state_at(al, be)[3]});
      }
    }

  } catch (const SolverError& e) {
    if (!opt.fallback_to_direct) throw;
    // (4.1) may not reconstruct the state where the premise broke down: start again from the initial state.
    // The macro points before the failure stay (accepted steps of the marked trajectory, already reported).
    res.first_kind.clear(), res.second_kind.clear();
    res.micro_cycles = 0, res.return_time.reset();
    const std::string why = std::string("the macro step kept failing (") + e.what() + ")";
    try {
      return direct(0.0, x0, why + ": integrated directly");
    } catch (const SolverError& d) {
      // say why the run was integrated directly: the direct failure alone ("too many steps" early in a long run)
      // hides that the averaging had failed first
      throw SolverError("marked_point_average", "a failed fallback", d.time(),
                        why + ", and the direct integration it fell back to failed too: " + d.what());
    }
  }

  // 3. hand over: a direct integration over the last nutation periods gives the final first-kind point
  return direct(t, st.state_at(al, be), "");
}

/// The time t_N of the first complete return of a direct run's first-kind marked points: the rising
/// crossing of the line through the first point across the initial drift (after a quarter of T, by
/// linear interpolation).
inline std::optional<double> marked_return_time(const CardanGyro<double>& g,
                                                const std::vector<MarkedPoint<double>>& first_kind, bool open) {
  if (first_kind.size() < 3) return std::nullopt;
  const auto& p0 = first_kind.front();
  const double va = first_kind[1].alpha - p0.alpha, vb = first_kind[1].beta - p0.beta;
  const double a0 = p0.alpha + (open ? 2 * std::numbers::pi * (va > 0 ? 1 : -1) : 0.0);
  const auto side = [&](const MarkedPoint<double>& p) { return (p.alpha - a0) * va + (p.beta - p0.beta) * vb; };
  for (std::size_t i = 1; i + 1 < first_kind.size(); ++i) {
    const auto &a = first_kind[i], &b = first_kind[i + 1];
    if (a.t - p0.t < 0.25 * g.return_time()) continue;
    if (side(a) < 0 && side(b) >= 0) return a.t + (b.t - a.t) * (-side(a)) / (side(b) - side(a));
  }
  return std::nullopt;
}

}  // namespace gyro
