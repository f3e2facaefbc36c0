// `gyro fluid-top`: the cubic of the fluid-filled top (seed 002 fragment), its roots and stability verdict.
//
// One CSV row per spin rate:
//   omega,stable,discriminant,root1_re,root1_im,root2_re,root2_im,root3_re,root3_im,sleeping_top_margin

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/csv.hpp"
#include "cli/range.hpp"
#include "cli/summary.hpp"
#include "gyro/models/fluid_top.hpp"

namespace {

struct FluidOptions {
  gyro::FluidTopParams q;
  std::string omega_range;
  std::string out = "-";
};

int run_fluid_top(const FluidOptions& o) {
  std::vector<double> omegas{o.q.omega};
  if (!o.omega_range.empty()) {
    const auto ax = gyro::cli::parse_range("omega-range", o.omega_range);
    omegas.clear();
    for (int i = 0; i < ax.n; ++i) omegas.push_back(ax[i]);
  }
  std::vector<gyro::FluidTop> tops;
  for (double w : omegas) {
    auto q = o.q;
    q.omega = w;
    tops.emplace_back(q);  // validates every point before writing
  }
  gyro::cli::CsvWriter csv(o.out, {"omega", "stable", "discriminant", "root1_re", "root1_im", "root2_re", "root2_im",
                                   "root3_re", "root3_im", "sleeping_top_margin"});
  for (const auto& t : tops) {
    const auto r = t.cubic_roots();
    csv.row({t.params().omega, t.stable() ? 1.0 : 0.0, t.discriminant(), r[0].real(), r[0].imag(), r[1].real(),
             r[1].imag(), r[2].real(), r[2].imag(), t.sleeping_top_margin()});
  }
  csv.flush();
  if (tops.size() == 1) {
    gyro::cli::Summary s;
    s.add("model", "fluid-filled top, sleeping motion (seed 002 fragment)");
    s.add("verdict", tops[0].stable() ? "stable (three real roots)" : "unstable (complex roots)");
    s.add("discriminant", tops[0].discriminant());
    s.add("sleeping-top margin (C+C2)^2 w^2 - 4AR", tops[0].sleeping_top_margin());
    std::cerr << "gyro fluid-top summary:\n";
    s.print(std::cerr);
  }
  return gyro::cli::kExitOk;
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
       sub.add_option("--omega", o->q.omega, "spin rate [rad/s]")->capture_default_str();
       sub.add_option("--omega-range", o->omega_range, "grid in omega: LO:HI:N");
       sub.add_option("--out", o->out, "CSV output (- = stdout)")->capture_default_str();
       return [o] { return run_fluid_top(*o); };
     }});

}  // namespace
