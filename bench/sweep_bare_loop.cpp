// The bare library loop the sweep benchmark (bench/sweep.cmake) measures `gyro sweep` against: the points of a
// sweep's CSV, read back, computed by a plain loop over the library with the options the subcommand uses, no CLI
// and no sweep layer. It checks that every result equals the sweep's kept text (the same arithmetic) and prints
// the seconds the loop took (steady clock, the loop only).
//
//   sweep_bare_loop atlas FILE.csv G NU      gyrocompass points (omega, mu, p columns): Floquet, rtol 1e-12
//   sweep_bare_loop cardan FILE.csv T_END    cardan points (beta0, a, phi columns): DOP853 to T_END, 1000 outputs

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/analysis/resonance.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/dop853.hpp"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) v.push_back(f);
  return v;
}

/// As the CLI's CSVs and summaries print a number (max_digits10).
std::string text(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, std::numeric_limits<double>::max_digits10);
  return std::string(b, r.ptr);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: sweep_bare_loop atlas FILE G NU | cardan FILE T_END\n";
    return 2;
  }
  const std::string mode = argv[1];
  std::ifstream in(argv[2]);
  std::string line;
  std::getline(in, line);  // the banner
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  const auto num = [](const std::string& s) { return std::strtod(s.c_str(), nullptr); };

  long mismatches = 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (mode == "atlas" && argc == 5) {
    // as `gyro gyrocompass` at one point: DOP853 at rtol, atol = rtol 1e-2, over one period
    gyro::BasicFloquetOptions<gyro::Dop853Options> fopt;
    fopt.driver.tolerances.rtol = 1e-12;
    fopt.driver.tolerances.atol = 1e-14;
    for (const auto& r : rows) {
      const gyro::GyrocompassParams<double> q{num(argv[3]), num(argv[4]), num(r[col.at("p")]), num(r[col.at("mu")]),
                                              num(r[col.at("omega")])};
      const gyro::StabilityPoint s = gyro::gyrocompass_stability(q, fopt);
      mismatches += text(s.max_abs_multiplier) != r[col.at("abs_lambda_max")];
    }
  } else if (mode == "cardan" && argc == 4) {
    // as `gyro cardan --t-end T`: DOP853 at rtol 1e-10, atol 1e-12, the compensating push, outputs every T/1000
    const double t_end = num(argv[3]);
    for (const auto& r : rows) {
      gyro::CardanParameters par;
      par.a = num(r[col.at("a")]);
      par.phi = num(r[col.at("phi")]);
      const gyro::CardanGyro<double> model(par);
      const auto x0 = gyro::CardanInitial::compensating(model, 0.3, num(r[col.at("beta0")])).state(model);
      gyro::Dop853Options d;
      d.tolerances.rtol = 1e-10;
      d.tolerances.atol = 1e-12;
      d.output = gyro::OutputSchedule::uniform(t_end / 1000);
      gyro::CardanGyro<double>::State last = x0;
      (void)gyro::integrate_dop853(model, 0.0, x0, t_end, [&](double, const auto& x) { last = x; return true; }, d);
      mismatches += text(last[0]) != r[col.at("final_alpha_rad")];
    }
  } else {
    std::cerr << "sweep_bare_loop: unknown mode or arguments\n";
    return 2;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%.6f %zu %ld\n", secs, rows.size(), mismatches);  // seconds, points, results unlike the sweep's
  return mismatches == 0 ? 0 : 1;
}
