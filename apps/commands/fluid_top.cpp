// `gyro fluid-top`: the cubic of the fluid-filled top (seed 002 fragment), its roots and stability verdict.
//
// One CSV row per spin rate:
//   omega,stable,discriminant,root1_re,root1_im,root2_re,root2_im,root3_re,root3_im,sleeping_top_margin

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "cli/csv.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/models/fluid_top.hpp"

namespace {

struct FluidOptions {
  gyro::FluidTopParams q;
  std::string omega_range;
  std::string out = "-", summary;
};

int run_fluid_top(const FluidOptions& o) {
  // the grid, computed point by point (nothing held per point): one pass validates every point before
  // anything is written, the second writes the rows as it goes; both poll the interrupt flag
  gyro::GridAxis ax{o.q.omega, o.q.omega, 1};
  const bool grid = !o.omega_range.empty();
  if (grid) ax = gyro::parse_grid_axis("omega-range", o.omega_range);
  const auto omega_at = [&](int i) { return grid ? ax[i] : o.q.omega; };
  const auto top_at = [&](int i) {
    auto q = o.q;
    q.omega = omega_at(i);
    return gyro::FluidTop(q);
  };
  constexpr int kPoll = 4096;  // points between two polls of the interrupt flag
  bool stopped = false;
  for (int i = 0; i < ax.n && !stopped; ++i) {
    (void)top_at(i);  // validates the point
    stopped = i % kPoll == kPoll - 1 && gyro::cli::interrupted();
  }
  gyro::cli::CsvWriter csv(o.out, {"omega", "stable", "discriminant", "root1_re", "root1_im", "root2_re", "root2_im",
                                   "root3_re", "root3_im", "sleeping_top_margin"});
  for (int i = 0; i < ax.n && !stopped; ++i) {
    const gyro::FluidTop t = top_at(i);
    const auto r = t.cubic_roots();
    csv.row({t.params().omega, t.stable() ? 1.0 : 0.0, t.discriminant(), r[0].real(), r[0].imag(), r[1].real(),
             r[1].imag(), r[2].real(), r[2].imag(), t.sleeping_top_margin()});
    stopped = i % kPoll == kPoll - 1 && gyro::cli::interrupted();
  }
  csv.close();
  gyro::cli::Summary s;
  s.add("model", "fluid-filled top, sleeping motion (seed 002 fragment)");
  if (ax.n == 1) {
    const gyro::FluidTop t = top_at(0);
    s.add("verdict", t.stable() ? "stable (three real roots)" : "unstable (complex roots)");
    s.add("discriminant", t.discriminant());
    s.add("sleeping-top margin (C+C2)^2 w^2 - 4AR", t.sleeping_top_margin());
  } else {
    s.add("points", static_cast<long>(ax.n));
  }
  s.add("rows written", csv.rows());
  if (stopped) std::cerr << "gyro fluid-top: interrupted after " << csv.rows() << " of " << ax.n << " points\n";
  return gyro::cli::finish_run("fluid-top", s, stopped, o.summary);
}

const bool registered_fluid_top = gyro::cli::register_command(
    {"fluid-top", "the cubic of the fluid-filled top and its stability verdict (seed 002 fragment)",
     [](CLI::App& sub) -> gyro::cli::RunFn {
       auto o = std::make_shared<FluidOptions>();
       sub.add_option("--A", o->q.A, "equatorial moment of the shell")->capture_default_str();
       sub.add_option("--C", o->q.C, "polar moment of the shell")->capture_default_str();
       sub.add_option("--A2", o->q.A2, "equatorial moment of the fluid")->capture_default_str();
       sub.add_option("--C2", o->q.C2, "polar moment of the fluid")->capture_default_str();
       sub.add_option("--mu", o->q.mu, "cavity parameter mu >= 0")->capture_default_str();
       sub.add_option("--R", o->q.R, "gravity-moment parameter")->capture_default_str();
       auto* omega = sub.add_option("--omega", o->q.omega, "spin rate [rad/s]")->capture_default_str();
       sub.add_option("--omega-range", o->omega_range, "grid in omega: LO:HI:N")->excludes(omega);
       sub.add_option("--out", o->out, "CSV output (- = stdout)")->capture_default_str();
       sub.add_option("--summary", o->summary, "write the summary as JSON");
       return [o] { return run_fluid_top(*o); };
     }});

}  // namespace
