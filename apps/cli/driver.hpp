#pragma once
/// @file
/// Choosing a driver by name at run time (the CLI, configuration files): one options value that holds
/// any driver's options, and `integrate` that dispatches on it. This is the only place where every driver
/// is instantiated for a model; the library's analyses are templated on the options type they are given.

#include <array>
#include <string>
#include <string_view>
#include <variant>

#include "gyro/errors.hpp"
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::cli {

using DriverOptions = std::variant<Dop853Options, CvodeOptions, ArkodeOptions>;

/// The driver names the CLI accepts, fastest non-stiff first.
inline constexpr std::array<std::string_view, 7> kDriverNames = {
    "dop853",          "cvode-adams", "cvode-adams-fixed-point", "cvode-bdf", "arkode-fehlberg78",
    "arkode-verner65", "arkode-dp745"};

/// Default options of the driver called `name`, with the given tolerances.
/// @throws InvalidParameter naming `driver` and the accepted names when `name` is unknown.
inline DriverOptions driver_options(std::string_view name, const Tolerances& tol = {}) {
  if (name == "dop853") {
    Dop853Options o;
    o.tolerances = tol;
    return o;
  }
  if (name.starts_with("cvode-")) {
    CvodeOptions o;
    o.tolerances = tol;
    if (name == "cvode-adams") return o;
    if (name == "cvode-adams-fixed-point") {
      o.iteration = CvodeOptions::Iteration::fixed_point;
      return o;
    }
    if (name == "cvode-bdf") {
      o.method = CvodeOptions::Method::bdf;
      return o;
    }
  }
  if (name.starts_with("arkode-")) {
    ArkodeOptions o;
    o.tolerances = tol;
    if (name == "arkode-fehlberg78") return o;
    if (name == "arkode-verner65") {
      o.table = ArkodeOptions::Table::verner_8_5_6;
      return o;
    }
    if (name == "arkode-dp745") {
      o.table = ArkodeOptions::Table::dormand_prince_7_4_5;
      return o;
    }
  }
  std::string names;
  for (auto n : kDriverNames) names += (names.empty() ? "" : ", ") + std::string(n);
  throw InvalidParameter("driver", "one of " + names, "'" + std::string(name) + "'");
}

/// `--driver auto` for the Cardan gyro: "taylor" or "dop853", whichever runs faster at this tolerance. The Taylor
/// driver's steps are bounded by the series' radius of convergence (7–12 per nutation cycle at any tolerance),
/// DOP853's grow as the tolerance loosens: at equal rtol (atol = rtol/100, the nutation benchmark's gyro over 10
/// base revolutions, the factored kernels) DOP853 is 1.2–1.3× faster at 1e-6, even at 1e-7, and 1.1–1.3× slower
/// at 1e-8, 1.6× at 1e-9 (docs/taylor.md).
inline constexpr double kTaylorMaxRtol = 1e-8;
inline std::string auto_driver(const Tolerances& tol) { return tol.rtol > kTaylorMaxRtol ? "dop853" : "taylor"; }

/// Sets the output schedule of whichever driver `opt` holds.
inline void set_output(DriverOptions& opt, const OutputSchedule& out) {
  std::visit([&](auto& o) { o.output = out; }, opt);
}

/// Integrates with whichever driver `opt` holds. SUNDIALS drivers need a double model.
template <OdeModel M, class Observer = NoObserver>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const DriverOptions& opt) {
  using Result = SolveResult<typename M::Scalar, M::kStateSize>;
  return std::visit(
      [&](const auto& o) -> Result {
        using O = std::decay_t<decltype(o)>;
        if constexpr (std::is_same_v<O, Dop853Options> || std::is_same_v<typename M::Scalar, double>) {
          return gyro::integrate(model, t0, x0, t_end, observer, o);
        } else {
          throw InvalidParameter("driver", "dop853 for a model whose Scalar is not double", "a SUNDIALS driver");
        }
      },
      opt);
}

}  // namespace gyro::cli
