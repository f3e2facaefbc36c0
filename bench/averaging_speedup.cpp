// Benchmark of the marked-point averaging driver (issue 4): for each μ, one base revolution of the
// released Cardan gyro, a direct run (rtol = atol = 1e-13, all marked points located) against the averaged
// driver (adaptive macro step), in the same process; each with DOP853 and with the Taylor driver (issue 13: the
// marked-point model's generated kernel; the averaged driver's micro-integrations on it). Prints the wall times,
// the speed-ups, the cycles each integrated, and the distance between the final first-kind marked points.
//   usage: averaging_speedup [--mu-min 1e-6] [--csv FILE]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/generated/taylor_kernels.hpp"
#include "gyro/ode/taylor.hpp"

namespace {

struct Direct {
  gyro::MarkedPoint<double> last{};
  long n = 0;
  double seconds = 0;
};

/// One direct run with the driver of `Options`, every first-kind point counted.
template <class Options>
Direct direct(const gyro::CardanGyro<double>& g, const gyro::CardanInitial& ic, double t_end) {
  Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-13;
  Direct d;
  const auto t0 = std::chrono::steady_clock::now();
  gyro::integrate(gyro::marked_point_events(g), 0.0, ic.state(g), t_end,
                  gyro::observe([](double, const auto&) {},
                                [&](const gyro::Event<double, 4>& e) {
                                  const auto m = gyro::to_marked_point(g, e);
                                  if (m.kind == gyro::MarkKind::first) d.last = m, ++d.n;
                                }),
                  o);
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

/// The averaged run with micro-integrations on the driver of `Micro`: the least wall time of 5 (the run is
/// short: the minimum keeps the machine's noise out of the ratio).
template <class Micro>
gyro::AveragingResult averaged(const gyro::CardanGyro<double>& g, const gyro::CardanInitial& ic, double t_end) {
  gyro::BasicAveragingOptions<Micro> ao;
  ao.macro_tol = 1e-5;  // gives ~1e-6 rad, well inside the 1e-4 rad the comparison asks for
  auto r = gyro::marked_point_average(g, ic, t_end, ao);
  for (int rep = 1; rep < 5; ++rep) {
    auto again = gyro::marked_point_average(g, ic, t_end, ao);
    if (again.wall_seconds < r.wall_seconds) r = std::move(again);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double mu_min = 1e-6;
  std::string csv;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--mu-min") && i + 1 < argc)
      mu_min = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc)
      csv = argv[++i];
  }
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "mu,a,direct_cycles,direct_wall_s,averaged_cycles,averaged_wall_s,ratio,final_point_distance_rad,"
           "macro_steps,direct_taylor_wall_s,averaged_taylor_micro_wall_s,ratio_taylor,final_point_distance_taylor_rad\n";
  }
  std::printf("%-8s %-4s %10s | %9s %9s %7s %9s | %9s %9s %7s %9s | %6s\n", "mu", "a", "direct cyc", "dop853 s",
              "avg s", "ratio", "|dx| rad", "taylor s", "avg s", "ratio", "|dx| rad", "macro");
  std::printf("%-8s %-4s %10s | %-37s | %-37s |\n", "", "", "", "DOP853 (direct; averaged micro)",
              "Taylor (direct; averaged micro)");
  for (double mu = 1e-3; mu >= mu_min * 0.999; mu /= 10) {
    for (double a : {0.0, 0.3}) {
      gyro::CardanParameters p;
      p.a = a, p.omega = 1, p.Omega = 1 / mu;
      const gyro::CardanGyro<double> g(p);
      const auto ic = gyro::CardanInitial::released(0.3, 0.2);
      const double t_end = 2 * M_PI;
      const Direct dd = direct<gyro::Dop853Options>(g, ic, t_end), dt = direct<gyro::TaylorOptions>(g, ic, t_end);
      const auto rd = averaged<gyro::Dop853Options>(g, ic, t_end);
      const auto rt = averaged<gyro::TaylorOptions>(g, ic, t_end);
      const auto dist = [](const gyro::MarkedPoint<double>& x, const gyro::MarkedPoint<double>& y) {
        return std::hypot(x.alpha - y.alpha, x.beta - y.beta);
      };
      const double ed = dist(rd.final_point, dd.last), et = dist(rt.final_point, dd.last);
      std::printf("%-8.0e %-4.1f %10ld | %9.3f %9.4f %7.1f %9.2e | %9.3f %9.4f %7.1f %9.2e | %6ld%s\n", mu, a, dd.n,
                  dd.seconds, rd.wall_seconds, dd.seconds / rd.wall_seconds, ed, dt.seconds, rt.wall_seconds,
                  dd.seconds / rt.wall_seconds, et, rd.macro_steps,
                  rd.fallback.empty() && rt.fallback.empty() ? "" : "  (fallback)");
      if (out)
        out << mu << ',' << a << ',' << dd.n << ',' << dd.seconds << ',' << rd.micro_cycles << ',' << rd.wall_seconds
            << ',' << dd.seconds / rd.wall_seconds << ',' << ed << ',' << rd.macro_steps << ',' << dt.seconds << ','
            << rt.wall_seconds << ',' << dd.seconds / rt.wall_seconds << ',' << et << '\n';
    }
  }
}
