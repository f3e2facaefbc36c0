#include "cli/sweep_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <toml++/toml.h>

#include "cli/config_table.hpp"
#include "cli/output.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/errors.hpp"
#include "gyro/version.hpp"

namespace gyro::cli {

namespace {

constexpr const char* kExpected = "a sweep spec (docs/sweep.md)";

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InvalidParameter("spec", kExpected, where + ": " + what);
}

/// The shortest text that reads back as the same double.
std::string exact_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// FNV-1a, 64 bits.
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// The options a sweep owns (its own --out) or that would write files from every point.
bool output_option(const std::string& key) {
  return key == "out" || key == "summary" || key == "marks" || key == "nmea" || key == "config";
}

/// A scalar TOML value as an option's text.
std::optional<std::string> scalar_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* d = n.as_floating_point()) return exact_text(d->get());
  if (const auto* b = n.as_boolean()) return std::string(b->get() ? "true" : "false");
  return std::nullopt;
}

/// "A:B" after "law:" -> (A, B), finite.
std::optional<std::pair<double, double>> two_numbers(std::string_view text) {
  const auto c = text.find(':');
  if (c == std::string_view::npos) return std::nullopt;
  double a = 0, b = 0;
  const auto ra = std::from_chars(text.data(), text.data() + c, a);
  const auto rb = std::from_chars(text.data() + c + 1, text.data() + text.size(), b);
  if (ra.ec != std::errc{} || ra.ptr != text.data() + c || rb.ec != std::errc{} ||
      rb.ptr != text.data() + text.size() || !std::isfinite(a) || !std::isfinite(b))
    return std::nullopt;
  return std::pair(a, b);
}

}  // namespace

double counter_uniform(std::uint64_t seed, std::uint64_t point, std::uint64_t variable, std::uint64_t draw) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ point);
  h = splitmix64(h ^ variable);
  h = splitmix64(h ^ draw);
  return (double(h >> 11) + 0.5) * 0x1p-53;  // in (0, 1): never 0, so log(u) is finite
}

SweepSpec SweepSpec::load(const std::string& path) {
  const TomlFile file = read_toml_file(path, "spec");
  const std::string& text = file.text;
  const toml::table& doc = file.table;
  const auto where = [&](const toml::source_region& r) { return path + ":" + std::to_string(r.begin.line); };
  const auto key_where = [&](const toml::key& k) { return where(k.source()); };

  SweepSpec spec;
  for (const auto& [key, node] : doc) {
    const std::string k(key.str());
    if (k != "command" && k != "keep" && k != "fixed" && k != "grid" && k != "monte_carlo")
      fail(key_where(key), "unknown key '" + k + "' (expected command, keep, [fixed], [grid], [monte_carlo])");
    if ((k == "fixed" || k == "grid" || k == "monte_carlo") && !node.is_table())
      fail(key_where(key), "'" + k + "' must be a table ([" + k + "])");
  }
  const toml::node* command = doc.get("command");
  if (command == nullptr) fail(path, "no 'command' (the subcommand to sweep, e.g. command = \"gyrocompass\")");
  if (!command->is_string()) fail(where(command->source()), "'command' must be a string");
  spec.command_ = command->as_string()->get();
  for (const auto& c : commands())
    if (c.name == spec.command_ && c.name != "sweep") spec.sub_ = &c;
  if (spec.sub_ == nullptr) {
    std::string names;
    for (const auto& c : commands())
      if (c.name != "sweep") names += (names.empty() ? "" : ", ") + c.name;
    fail(where(command->source()), "command '" + spec.command_ + "' is not a subcommand (one of " + names + ")");
  }
  CLI::App proto{spec.sub_->description, spec.sub_->name};
  (void)setup_subcommand(*spec.sub_, proto);

  std::set<std::string> seen;  // every option set once, in one section
  const auto option_key = [&](const toml::key& key, const char* section) {
    const std::string k(key.str());
    if (proto.get_option_no_throw("--" + k) == nullptr || k == "help")
      fail(key_where(key), "[" + std::string(section) + "] '" + k + "' is not an option of " + spec.command_);
    if (output_option(k))
      fail(key_where(key), "[" + std::string(section) + "] '" + k +
                               "': the sweep writes no file per point (its rows go to gyro sweep --out)");
    if (!seen.insert(k).second) fail(key_where(key), "'" + k + "' is set twice (in one section only)");
    return k;
  };

  if (const toml::table* fixed = doc["fixed"].as_table()) {
    for (const auto& [key, node] : *fixed) (void)option_key(key, "fixed");
    spec.fixed_ = table_arguments(*fixed, text, path, proto, "spec");
  }

  if (const toml::table* grid = doc["grid"].as_table()) {
    for (const auto& [kp, np] : in_file_order(*grid)) {
      const std::string k = option_key(*kp, "grid");
      SweepAxis axis{k, {}};
      if (const auto* arr = np->as_array()) {
        if (arr->empty()) fail(key_where(*kp), "[grid] '" + k + "': an empty list");
        for (const auto& e : *arr) {
          const auto t = scalar_text(e);
          if (!t) fail(where(e.source()), "[grid] '" + k + "': a list of numbers, strings or booleans");
          axis.values.push_back(*t);
        }
      } else if (const auto* s = np->as_string()) {
        std::string range = s->get();
        const bool log = range.size() > 4 && range.compare(range.size() - 4, 4, ":log") == 0;
        if (log) range.resize(range.size() - 4);
        GridAxis g;
        try {
          g = parse_grid_axis(k, range);
        } catch (const InvalidParameter& e) {
          fail(where(np->source()), "[grid] '" + k + "' = '" + s->get() +
                                        "': expected LO:HI:N (both ends included) or LO:HI:N:log with finite LO < HI "
                                        "and an integer N >= 2" + (log ? ", LO > 0" : ""));
        }
        if (log && !(g.lo > 0))
          fail(where(np->source()), "[grid] '" + k + "' = '" + s->get() + "': a logarithmic axis needs LO > 0");
        for (int i = 0; i < g.n; ++i) {
          // computed, never accumulated; the ends exactly LO and HI
          const double v = !log ? g[i] : i == g.n - 1 ? g.hi : g.lo * std::pow(g.hi / g.lo, double(i) / (g.n - 1));
          axis.values.push_back(exact_text(v));
        }
      } else {
        fail(key_where(*kp), "[grid] '" + k + "': expected \"LO:HI:N\", \"LO:HI:N:log\" or a list");
      }
      spec.cells_ *= static_cast<long>(axis.values.size());
      if (spec.cells_ > (1L << 40)) fail(key_where(*kp), "[grid]: more than 2^40 points");
      spec.grid_.push_back(std::move(axis));
    }
  }
  if (const toml::table* mc = doc["monte_carlo"].as_table()) {
    bool has_samples = false, has_seed = false;
    for (const auto& [kp, np] : in_file_order(*mc)) {
      const std::string k(kp->str());
      if (k == "samples" || k == "seed") {
        const auto v = np->value_exact<std::int64_t>();
        if (!v || *v < (k == "samples" ? 1 : 0))
          fail(where(np->source()), "[monte_carlo] '" + k + "': expected an integer " +
                                        (k == "samples" ? ">= 1" : ">= 0"));
        if (k == "samples")
          spec.samples_ = static_cast<long>(*v), has_samples = true;
        else
          spec.seed_ = static_cast<std::uint64_t>(*v), has_seed = true;
        continue;
      }
      option_key(*kp, "monte_carlo");
      const auto* s = np->as_string();
      const std::string law_text = s ? s->get() : std::string();
      const auto colon = law_text.find(':');
      const std::string law = law_text.substr(0, colon);
      const auto ab = colon == std::string::npos ? std::nullopt : two_numbers(std::string_view(law_text).substr(colon + 1));
      SweepRandom r{k, SweepRandom::Law::uniform, 0, 1};
      if (law == "normal")
        r.law = SweepRandom::Law::normal;
      else if (law == "log-uniform")
        r.law = SweepRandom::Law::log_uniform;
      else if (law != "uniform")
        fail(where(np->source()), "[monte_carlo] '" + k + "': expected \"uniform:LO:HI\", \"normal:MEAN:SD\" or "
                                  "\"log-uniform:LO:HI\", got " + (s ? "'" + law_text + "'" : "a non-string"));
      const bool ok = ab && (r.law == SweepRandom::Law::normal ? ab->second >= 0 : ab->first < ab->second) &&
                      (r.law != SweepRandom::Law::log_uniform || ab->first > 0);
      if (!ok)
        fail(where(np->source()), "[monte_carlo] '" + k + "' = '" + law_text + "': expected finite " +
                                      (r.law == SweepRandom::Law::normal ? "MEAN:SD with SD >= 0"
                                       : r.law == SweepRandom::Law::log_uniform ? "0 < LO < HI"
                                                                                 : "LO < HI"));
      r.a = ab->first, r.b = ab->second;
      spec.random_.push_back(r);
    }
    if (!has_samples) fail(where(mc->source()), "[monte_carlo] has no 'samples' (the number of draws)");
    if (!has_seed) fail(where(mc->source()), "[monte_carlo] has no 'seed' (an integer >= 0: the draws are a function of it)");
  }
  if (const toml::node* keep = doc.get("keep")) {
    const auto* arr = keep->as_array();
    if (arr == nullptr) fail(where(keep->source()), "'keep' must be a list of result names");
    std::set<std::string> names;
    for (const auto& e : *arr) {
      const auto* s = e.as_string();
      const std::string name = s ? s->get() : std::string();
      if (s == nullptr || name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
        fail(where(e.source()), "'keep': expected result names (a summary's machine key or a column of the last row)");
      if (!names.insert(name).second) fail(where(e.source()), "'keep': '" + name + "' is named twice");
      const auto in = spec.input_names();
      if (name == "index" || name == "status" || name == "message" || std::find(in.begin(), in.end(), name) != in.end())
        fail(where(e.source()), "'keep': '" + name + "' is a column of the sweep already (index, the inputs, status, "
                                "message)");
      spec.keep_.push_back(name);
    }
  }
  if (spec.samples_ > (1L << 40) / spec.cells_) fail(path, "more than 2^40 points");
  spec.points_ = spec.cells_ * spec.samples_;

  std::string canon = std::string(gyro::kVersion) + "\n" + spec.command_ + "\n";
  for (const auto& a : spec.fixed_) canon += a + "\x1f";
  for (const auto& a : spec.grid_) {
    canon += "\ngrid " + a.key;
    for (const auto& v : a.values) canon += "\x1f" + v;
  }
  for (const auto& r : spec.random_)
    canon += "\nrandom " + r.key + " " + std::to_string(int(r.law)) + " " + exact_text(r.a) + " " + exact_text(r.b);
  canon += "\nsamples " + std::to_string(spec.samples_) + " seed " + std::to_string(spec.seed_) + "\nkeep";
  for (const auto& k : spec.keep_) canon += " " + k;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(canon)));
  spec.digest_ = hex;
  return spec;
}

std::vector<std::string> SweepSpec::input_names() const {
  std::vector<std::string> names;
  for (const auto& a : grid_) names.push_back(a.key);
  for (const auto& r : random_) names.push_back(r.key);
  return names;
}

std::vector<std::string> SweepSpec::inputs(long i) const {
  std::vector<std::string> v;
  long cell = i / samples_;
  for (const auto& a : grid_) {  // the first axis fastest
    const long n = static_cast<long>(a.values.size());
    v.push_back(a.values[static_cast<std::size_t>(cell % n)]);
    cell /= n;
  }
  for (std::size_t k = 0; k < random_.size(); ++k) {
    const SweepRandom& r = random_[k];
    const auto p = static_cast<std::uint64_t>(i);
    const double u = counter_uniform(seed_, p, k, 0);
    double x = 0;
    switch (r.law) {
      case SweepRandom::Law::uniform:
        x = r.a + u * (r.b - r.a);
        break;
      case SweepRandom::Law::log_uniform:
        x = std::exp(std::log(r.a) + u * (std::log(r.b) - std::log(r.a)));
        break;
      case SweepRandom::Law::normal:  // Box-Muller over two draws of the same key
        x = r.a + r.b * std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * counter_uniform(seed_, p, k, 1));
        break;
    }
    v.push_back(exact_text(x));
  }
  return v;
}

std::vector<std::string> SweepSpec::arguments(long i) const {
  std::vector<std::string> args = fixed_;
  const std::vector<std::string> in = inputs(i);
  const std::vector<std::string> names = input_names();
  for (std::size_t k = 0; k < in.size(); ++k) args.push_back("--" + names[k] + "=" + in[k]);
  return args;
}

std::string SweepSpec::banner() const {
  return "# gyro sweep " + digest_ + " " + command_ + " " + std::to_string(points_) + " points";
}

}  // namespace gyro::cli
