// `gyro horizon`: the gyrohorizoncompass on a manoeuvring ship (seed 002), streaming CSV; and
// `gyro horizon --estimate-delta FILE`: the imbalance δ from a fixed-base azimuth record.

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/azimuth_record.hpp"
#include "cli/checkpoint.hpp"
#include "cli/command.hpp"
#include "cli/csv.hpp"
#include "cli/nmea.hpp"
#include "cli/output.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/models/horizon_observables.hpp"
#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/heading.hpp"
#include "gyro/models/helm.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/local_frames.hpp"
#include "gyro/models/track.hpp"

namespace {

using gyro::deg;

struct Options {
  double latitude_deg = 60, longitude_deg = 0;
  double speed = 0, course_deg = 0;
  std::string route = "rhumb";
  std::string earth = "sphere";  // sphere (the papers') or wgs84
  std::string manoeuvre = "none";
  double manoeuvre_start = 3600;    // [s]
  double speed_final = 10;          // speed-change [m/s]
  double manoeuvre_duration = 600;  // speed-change [s]
  double turn_angle_deg = 90;       // turn
  double turn_rate_deg_s = 1;       // turn, circulation [deg/s]
  double delta = 0, detuning = 0;
  double tilt0_arcmin = 0, tilt0_azimuth_deg = 0;
  std::string start = "ideal";
  double t_end = 86400, dt_out = 60, rtol = 1e-11;
  std::string out = "-", summary, estimate_delta;
  std::string nmea;        // NMEA 0183 output (- = stdout); empty: none
  double nmea_rate = 1;    // [Hz]
  bool nmea_rate_given = false;
  bool latitude_given = false;  // --latitude-deg typed (the estimator otherwise takes the record's)
  std::string trajectory;        // a logged track (CSV or NMEA 0183); empty: the manoeuvre options
  double track_smoothing = 30;   // τ [s] (gyro/models/track.hpp)
  double track_max_gap = 60;     // [s]
  std::string helm;              // a schedule of helm commands (CSV t,speed,course_deg); empty: none
  double helm_smoothing = 60;    // [s]
  bool t_end_given = false;
  gyro::cli::CheckpointOptions checkpoint;  // --checkpoint, --checkpoint-every, --resume
};

/// The helm commands of --helm FILE: a CSV whose header names t [s], speed [m/s] and course_deg, one command a row.
/// @throws InvalidParameter naming the file and line of a malformed row or a missing column.
std::vector<gyro::HelmCommand> read_helm_schedule(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw gyro::InvalidParameter("helm", "a readable CSV file", "'" + path + "'");
  std::string raw;
  long line = 0;
  int col[3] = {-1, -1, -1};
  std::size_t columns = 0;
  std::vector<gyro::HelmCommand> out;
  while (std::getline(in, raw)) {
    ++line;
    const std::string_view text = gyro::detail::trim(raw);
    if (text.empty()) continue;
    const auto f = gyro::detail::split(text, ',');
    if (columns == 0) {
      static constexpr std::string_view kNames[3] = {"t", "speed", "course_deg"};
      for (std::size_t i = 0; i < f.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (gyro::detail::trim(f[i]) == kNames[k]) col[k] = int(i);
      if (col[0] < 0 || col[1] < 0 || col[2] < 0)
        throw gyro::InvalidParameter("helm", "a CSV header with the columns t, speed, course_deg ('" + path + "')",
                                     "'" + std::string(text) + "'");
      columns = f.size();
      continue;
    }
    std::optional<double> v[3];
    if (f.size() == columns)
      for (int k = 0; k < 3; ++k) v[k] = gyro::detail::number(f[col[k]]);
    if (!v[0] || !v[1] || !v[2])
      throw gyro::InvalidParameter("helm", "rows of numbers t, speed, course_deg (" + path + " line " +
                                               std::to_string(line) + ")",
                                   "'" + std::string(text) + "'");
    out.push_back({*v[0], *v[1], deg(*v[2])});
  }
  return out;
}

/// What a replayed track reports in the summary.
struct TrackReport {
  std::size_t fixes = 0, bad_lines = 0;
  double rms_residual = 0, knot_spacing = 0;
  gyro::TrackAgreement agreement;  // the smoothed speed and course against the logged ones, 3τ from the ends
};

/// The smoothed track of --trajectory (gyro/models/track.hpp), its bad lines reported on standard error (the first
/// ten, then their count), the run's t-end defaulting to its last fix, its start position put into o.
/// @throws InvalidParameter for an unreadable or unusable log, a gap, or an inconsistent trajectory.
gyro::AnyBaseTrajectory<double> make_track(Options& o, const gyro::EarthParameters& E, TrackReport& report) {
  if (o.manoeuvre != "none")
    throw gyro::InvalidParameter("manoeuvre", "none with --trajectory (the track is the motion)", "'" + o.manoeuvre + "'");
  if (!o.helm.empty())
    throw gyro::InvalidParameter("helm", "no --helm with --trajectory (the track is the motion)", "'" + o.helm + "'");
  std::ifstream in(o.trajectory);
  if (!in) throw gyro::InvalidParameter("trajectory", "a readable CSV or NMEA 0183 file", "'" + o.trajectory + "'");
  const gyro::TrackLog log = gyro::read_track(in);
  for (std::size_t i = 0; i < log.bad.size() && i < 10; ++i)
    std::cerr << "gyro horizon: " << o.trajectory << ":" << log.bad[i].line << ": " << log.bad[i].what << "\n";
  if (log.bad.size() > 10) std::cerr << "gyro horizon: " << o.trajectory << ": " << log.bad.size() - 10 << " more bad lines\n";
  gyro::require_usable(log, o.trajectory);
  gyro::SmoothedTrack<double> track(E, log.fixes, {o.track_smoothing, 0, o.track_max_gap});
  if (!o.t_end_given) o.t_end = track.span();
  gyro::detail::require_positive("t-end", o.t_end);
  track.check_span(o.t_end);
  gyro::require_consistent_base_trajectory(track, E, 0, o.t_end);
  o.latitude_deg = log.fixes.front().latitude * 180 / std::numbers::pi;
  o.longitude_deg = log.fixes.front().longitude * 180 / std::numbers::pi;
  report = {log.fixes.size(), log.bad.size(), track.rms_residual(), track.knot_spacing(),
            gyro::compare_with_log(track, E, log.fixes, 3 * o.track_smoothing)};
  return track;
}

/// A number as typed (the shortest text that reads back as it): 0.7, not 0.69999999999999996.
std::string as_typed(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// The output plan of a run with NMEA: the integration's outputs every `dt` seconds (t = k dt), a CSV row every
/// `csv_every`-th and the NMEA sentences every `nmea_every`-th of them. Without NMEA: dt = dt-out, both 1.
/// With it, dt-out and the sentence period 1/rate must be whole multiples of the shorter of the two, so that
/// every CSV row and every sentence falls on the integration's outputs (no output cuts a step: the numbers of the
/// CSV rows are those of a run without --nmea, to round-off in the times).
struct OutputPlan {
  double dt = 60;
  long csv_every = 1, nmea_every = 1;
};

OutputPlan output_plan(const Options& o) {
  if (o.nmea.empty()) {
    if (o.nmea_rate_given)
      throw gyro::InvalidParameter("nmea-rate", "--nmea FILE|- with it", as_typed(o.nmea_rate));
    return {o.dt_out, 1, 1};
  }
  gyro::detail::require_positive("nmea-rate", o.nmea_rate);
  if (o.nmea == "-" && o.out == "-")
    throw gyro::InvalidParameter("nmea", "a file, or --out FILE, when the CSV goes to standard output (--out -)",
                                 "'-'");
  // main checks --out and --summary (cli/output.hpp kOutputOptions); --nmea here, with its collisions
  std::vector<gyro::cli::OutputPath> outs{{"out", o.out}};
  if (!o.summary.empty()) outs.push_back({"summary", o.summary});
  if (gyro::cli::nmea::is_udp(o.nmea))
    (void)gyro::cli::nmea::parse_udp(o.nmea);  // an address, not a file: validated here
  else
    outs.push_back({"nmea", o.nmea});
  gyro::cli::validate_outputs(outs);
  const double ratio = o.dt_out * o.nmea_rate;  // sentence periods per CSV row
  const auto whole = [](double x, long& n) {
    if (!(x < 1e12)) return false;  // lround's range; no run has that many outputs per row or rows per output
    n = std::lround(x);
    return n >= 1 && std::abs(x - double(n)) <= 1e-9 * x;
  };
  long n = 0;
  if (ratio >= 1 && whole(ratio, n)) return {1 / o.nmea_rate, n, 1};
  if (ratio < 1 && whole(1 / ratio, n)) return {o.dt_out, 1, n};
  throw gyro::InvalidParameter("nmea-rate",
                               "a rate with dt-out x rate or 1/(dt-out x rate) a whole number (dt-out = " +
                                   as_typed(o.dt_out) + " s)",
                               as_typed(o.nmea_rate));
}

void validate_latitude_deg(double lat) {
  gyro::detail::require_finite("latitude-deg", lat);
  if (!(std::abs(lat) < 90))
    throw gyro::InvalidParameter("latitude-deg", "|latitude-deg| < 90", gyro::detail::format_value(lat));
}

/// The Earth of --earth.
gyro::EarthParameters earth_model(const Options& o) {
  if (o.earth == "sphere") return gyro::EarthParameters::sphere();
  if (o.earth == "wgs84") return gyro::EarthParameters::wgs84();
  throw gyro::InvalidParameter("earth", "sphere or wgs84", "'" + o.earth + "'");
}

/// The manoeuvres on an ellipsoid, steered by a helm (models/helm.hpp: a CommandedRoute over the ellipsoid's
/// transport rate): a held course is a rhumb line, a speed change and a turn are linear ramps of the speed and
/// of the course (the sphere's closed forms have a cosine speed profile and a small-circle turn at the same rate).
gyro::AnyBaseTrajectory<double> make_steered_base(const Options& o, const gyro::EarthParameters& E) {
  if (o.route != "rhumb")
    throw gyro::InvalidParameter("route", "rhumb with --earth wgs84 (courses are held as rhumb lines)",
                                 "'" + o.route + "'");
  const gyro::GeoPoint start{deg(o.latitude_deg), deg(o.longitude_deg)};
  const double course = deg(o.course_deg);
  std::vector<gyro::HelmCommand> commands;
  double smoothing = 60;  // unused when nothing is commanded
  if (o.manoeuvre == "speed-change") {
    gyro::detail::require_non_negative("speed-final", o.speed_final);
    gyro::detail::require_non_negative("manoeuvre-start", o.manoeuvre_start);
    gyro::detail::require_positive("manoeuvre-duration", o.manoeuvre_duration);
    commands.push_back({o.manoeuvre_start, o.speed_final, course});
    smoothing = o.manoeuvre_duration;
  } else if (o.manoeuvre == "turn") {
    gyro::detail::require_positive("speed", o.speed);
    gyro::detail::require_non_negative("manoeuvre-start", o.manoeuvre_start);
    gyro::detail::require_positive("turn-rate-deg-s", o.turn_rate_deg_s);
    if (!(std::abs(o.turn_angle_deg) > 0 && std::abs(o.turn_angle_deg) < 180))
      throw gyro::InvalidParameter("turn-angle-deg", "0 < |turn-angle-deg| < 180 with --earth wgs84 (a helm turns the short way)",
                                   as_typed(o.turn_angle_deg));
    commands.push_back({o.manoeuvre_start, o.speed, course + deg(o.turn_angle_deg)});
    smoothing = std::abs(o.turn_angle_deg) / o.turn_rate_deg_s;
  } else if (o.manoeuvre != "none") {
    throw gyro::InvalidParameter("manoeuvre", "none, speed-change or turn with --earth wgs84", "'" + o.manoeuvre + "'");
  }
  return gyro::CommandedRoute<double>(E, start, gyro::Helm::steady(o.speed, course), std::move(commands), smoothing,
                                      o.t_end);
}

gyro::AnyBaseTrajectory<double> make_base(const Options& o, const gyro::EarthParameters& E) {
  if (!o.helm.empty()) {  // a commanded route: the helm holds --speed, --course-deg until the first command
    if (o.manoeuvre != "none")
      throw gyro::InvalidParameter("manoeuvre", "none with --helm (the commands are the manoeuvre)",
                                   "'" + o.manoeuvre + "'");
    gyro::detail::require_positive("helm-smoothing-s", o.helm_smoothing);
    if (o.route != "rhumb")
      throw gyro::InvalidParameter("route", "rhumb with --helm (a held course is a rhumb line)", "'" + o.route + "'");
    return gyro::CommandedRoute<double>(E, {deg(o.latitude_deg), deg(o.longitude_deg)},
                                        gyro::Helm::steady(o.speed, deg(o.course_deg)), read_helm_schedule(o.helm),
                                        o.helm_smoothing, o.t_end);
  }
  if (E.ellipsoidal()) return make_steered_base(o, E);
  const gyro::GeoPoint start{deg(o.latitude_deg), deg(o.longitude_deg)};
  const auto route = o.route == "great-circle" ? gyro::Route::great_circle : gyro::Route::rhumb_line;
  const double course = deg(o.course_deg);
  if (o.manoeuvre == "none") {
    if (o.speed == 0) return gyro::at_rest<double>(E, start);
    return gyro::straight_run<double>(E, start, course, o.speed, route);
  }
  if (o.manoeuvre == "speed-change")
    return gyro::speed_change<double>(E, start, course, o.speed, o.speed_final, o.manoeuvre_start, o.manoeuvre_duration,
                                      route);
  if (o.manoeuvre == "turn")
    return gyro::turn<double>(E, start, course, o.speed, o.manoeuvre_start, deg(o.turn_angle_deg),
                              deg(o.turn_rate_deg_s), route);
  if (o.manoeuvre == "circulation") return gyro::circulation<double>(E, start, course, o.speed, deg(o.turn_rate_deg_s));
  throw gyro::InvalidParameter("manoeuvre", "none, speed-change, turn or circulation", "'" + o.manoeuvre + "'");
}

int estimate(const Options& o) {
  if (o.latitude_given) validate_latitude_deg(o.latitude_deg);
  std::ifstream in(o.estimate_delta);
  if (!in) throw gyro::InvalidParameter("estimate-delta", "a readable CSV file", "'" + o.estimate_delta + "'");
  const auto rec = gyro::cli::read_azimuth_record(in, o.estimate_delta);
  // the latitude: the record's own (a `gyro horizon` CSV has it; estimate_imbalance checks that it is constant),
  // else --latitude-deg; both must agree
  const std::optional<double> own = gyro::record_latitude(rec);
  if (!own && !o.latitude_given)
    throw gyro::InvalidParameter("latitude-deg", "the record's latitude (the record has no latitude_deg column)",
                                 "none");
  if (own && o.latitude_given && std::abs(*own - deg(o.latitude_deg)) > gyro::kFixedBaseTolerance)
    throw gyro::InvalidParameter("latitude-deg",
                                 "the record's own latitude " + gyro::detail::degrees_text(*own) +
                                     " deg (its latitude_deg column), or no --latitude-deg",
                                 as_typed(o.latitude_deg));
  const double latitude = own ? *own : deg(o.latitude_deg);
  gyro::cli::throw_if_interrupted();
  const auto est = gyro::estimate_imbalance(rec, latitude);
  gyro::cli::throw_if_interrupted();  // an estimate finished after an interrupt is not reported as a result
  gyro::cli::Summary s;
  s.add("delta [rad]", est.delta);
  s.add("delta standard error [rad]", est.delta_std_error);
  s.add("delta fit standard error [rad]", est.delta_fit_std_error);
  s.add("delta model error [rad]", est.delta_model_error);
  s.add("detection z = A^2 N/(4 sigma^2)", est.detection_z);
  s.add("detection threshold (false alarm 1e-3)", est.detection_threshold);
  s.add("pulsation period T [h]", est.pulsation_period / 3600);
  s.add("pulsation period standard error [h]", est.pulsation_period_std_error / 3600);
  s.add("node spacing T/2 [h]", est.node_spacing / 3600);
  s.add("schuler period [min]", est.schuler_period / 60);
  s.add("fit rms residual [rad]", est.rms_residual);
  s.add("samples", est.samples);
  s.add("record duration [h]", est.duration / 3600);
  s.add("latitude [deg]", own ? *own * 180 / std::numbers::pi : o.latitude_deg);  // as typed when given
  s.add("latitude from", own ? "the record" : "--latitude-deg");
  // a captured run (the Python package, a sweep's point) keeps the summary: no report
  if (gyro::cli::current_run_context()) {
    gyro::cli::report_summary("horizon", s, o.summary);
    return gyro::cli::kExitOk;
  }
  // the report is the result: written whole and checked (a full standard output is an I/O error, exit 4)
  std::ostringstream report;
  report << "gyro horizon: imbalance estimate from " << o.estimate_delta << "\n";
  s.print(report);
  gyro::cli::write_file_atomically("-", report.str());
  if (!o.summary.empty()) s.write_json(o.summary);
  return gyro::cli::kExitOk;
}

int run(Options o) {
  if (!o.estimate_delta.empty()) {
    if (!o.nmea.empty()) throw gyro::InvalidParameter("nmea", "no NMEA output with --estimate-delta", "'" + o.nmea + "'");
    return estimate(o);
  }
  validate_latitude_deg(o.latitude_deg);
  gyro::detail::require_finite("longitude-deg", o.longitude_deg);
  gyro::detail::require_finite("course-deg", o.course_deg);
  gyro::detail::require_non_negative("speed", o.speed);
  gyro::detail::require_positive("t-end", o.t_end);
  gyro::detail::require_positive("dt-out", o.dt_out);
  gyro::cli::require_tolerance("rtol", o.rtol);
  gyro::detail::require_finite("tilt0-arcmin", o.tilt0_arcmin);
  // a tilt of the vertical by 90 deg or more is no initial error of a horizon compass (10800' would be upside down)
  if (!(std::abs(o.tilt0_arcmin) < 5400))
    throw gyro::InvalidParameter("tilt0-arcmin", "|tilt0| < 5400 (90 deg)", gyro::detail::format_value(o.tilt0_arcmin));
  // a manoeuvre begun before t = 0 would start the compass in a steady state the ship is not in
  gyro::detail::require_non_negative("manoeuvre-start", o.manoeuvre_start);
  gyro::detail::require_finite("tilt0-azimuth-deg", o.tilt0_azimuth_deg);
  if (o.start != "ideal" && o.start != "steady")
    throw gyro::InvalidParameter("start", "ideal (1.5) or steady (the imbalanced compass's quasi-steady state)",
                                 "'" + o.start + "'");
  if (o.start == "steady" && o.tilt0_arcmin != 0)
    throw gyro::InvalidParameter("tilt0-arcmin", "0 with --start steady", gyro::detail::format_value(o.tilt0_arcmin));

  const OutputPlan plan = output_plan(o);
  gyro::cli::validate_checkpoint_options(o.checkpoint, {{"out", o.out}});
  const bool checkpointing = !o.checkpoint.path.empty() || !o.checkpoint.resume.empty();
  if (checkpointing && !o.nmea.empty())
    throw gyro::InvalidParameter("nmea", "no NMEA output with --checkpoint or --resume (sentences sent cannot be taken back)",
                                 "'" + o.nmea + "'");

  const gyro::EarthParameters E = earth_model(o);
  TrackReport track;
  auto base = o.trajectory.empty() ? make_base(o, E) : make_track(o, E, track);
  // a rhumb line that reaches a pole before the end: named as typed, --t-end or (at the default span) --speed
  try {
    base.check_span(o.t_end);
  } catch (const gyro::InvalidParameter& e) {
    if (e.field() != "t_end") throw;
    const std::string span = "--t-end " + gyro::detail::format_value(o.t_end) + " s at --speed " +
                             gyro::detail::format_value(o.speed) + " m/s";
    throw gyro::InvalidParameter(o.t_end_given ? "t-end" : "speed",
                                 "a route that does not reach a pole within the run (" + span + ")",
                                 gyro::detail::format_value(o.t_end_given ? o.t_end : o.speed));
  }
  gyro::HorizonCompassParameters p;
  p.earth = E;
  p.delta = o.delta;
  p.detuning = o.detuning;
  const gyro::HorizonCompass<double> compass(p, std::move(base));
  const double tilt = deg(o.tilt0_arcmin / 60), az0 = deg(o.tilt0_azimuth_deg);
  const auto x0 = o.start == "steady" ? compass.steady_start(0)
                                      : compass.tilted_start(0, tilt * std::cos(az0), tilt * std::sin(az0));

  // the navigation columns come after the original eight, so readers of those keep working (docs/navigation.md)
  gyro::cli::CsvWriter csv(o.out, {"t", "tilt_n", "tilt_e", "azimuth_error", "latitude_deg", "longitude_deg",
                                   "norm_r_minus_1", "h_dot_r", "indicated_heading_deg", "true_heading_deg",
                                   "heading_error_deg", "speed_error_deg"});
  std::unique_ptr<gyro::cli::nmea::Writer> nmea;
  if (!o.nmea.empty()) nmea = std::make_unique<gyro::cli::nmea::Writer>(o.nmea);
  gyro::cli::Progress progress(0, o.t_end);
  double max_tilt = 0, max_az = 0, max_norm = 0, max_hr = 0, t_last = 0;
  // the heading of a ship at rest (no course over ground) is the --course-deg it is moored on
  const double heading_at_rest = deg(o.course_deg);
  double max_heading_error = 0, max_corrected = 0;
  gyro::HeadingObservables<double> last_heading{};
  gyro::HorizonIntegrationOptions hopt;
  hopt.dt_out = plan.dt;
  hopt.rtol = o.rtol;
  const auto wall0 = std::chrono::steady_clock::now();
  // a checkpoint holds the options (checked on --resume) and the summary's running figures
  std::optional<gyro::cli::Checkpoint> resumed;
  if (!o.checkpoint.resume.empty()) resumed = gyro::cli::read_checkpoint(o.checkpoint.resume, "horizon", "dop853");
  const auto figures = [&] {
    return std::vector<double>{t_last, max_tilt, max_az, max_norm, max_hr, max_heading_error, max_corrected,
                               last_heading.indicated, last_heading.true_heading, last_heading.error,
                               last_heading.speed_error, last_heading.compass_north_azimuth};
  };
  if (resumed) {
    const auto& f = resumed->figures;
    if (f.size() != figures().size())
      throw gyro::InvalidParameter("resume", "a checkpoint of this run", "'" + o.checkpoint.resume + "' (corrupt figures)");
    t_last = f[0], max_tilt = f[1], max_az = f[2], max_norm = f[3], max_hr = f[4], max_heading_error = f[5];
    max_corrected = f[6];
    last_heading = {f[7], f[8], f[9], f[10], f[11]};
    gyro::cli::resume_outputs(o.checkpoint.resume, *resumed, {&csv});
  }
  gyro::cli::Checkpointer checkpointer(o.checkpoint, "horizon", "dop853", {&csv}, resumed ? resumed->wall_seconds : 0);
  const gyro::ScheduleCheckpoints sched = checkpointer.schedule(figures, resumed ? &*resumed : nullptr);
  // checkpointing: an interrupt stops the run at the next step boundary (a checkpoint), not at an output
  const auto go_on = [&] { return checkpointing || !gyro::cli::interrupted(); };
  try {
    // the model polls the interrupt flag at every right-hand side (InterruptibleModel, bit for bit the compass's
    // arithmetic): a run whose outputs are far apart stops too; a checkpointed run stops at the next step
    // boundary instead, where its checkpoint is written (the poll disarmed)
    gyro::cli::InterruptPoll poll;
    poll.armed = !checkpointing;
    gyro::integrate_horizon(
        gyro::cli::InterruptibleModel(compass, poll), 0, x0, o.t_end,
        [&](double t, const auto& x) {
          gyro::cli::require_finite_state(t, x);
          t_last = t;
          // the outputs come at t = k dt exactly (integrate_piecewise computes them so), then t_end
          const long k = std::lround(t / plan.dt);
          const bool on_grid = t == double(k) * plan.dt;
          const auto b = compass.base().sample(t);
          const auto hd = gyro::heading_observables(E, b, x, heading_at_rest);
          if (nmea && on_grid && k % plan.nmea_every == 0) {
            gyro::HorizonCompass<double>::State dx;
            compass.rhs(t, x, dx);
            const double rot = gyro::indicated_heading_rate<double>(E, b, x.template head<3>(), dx.template head<3>());
            const double heading = gyro::heading_deg(hd.indicated);  // what a gyrocompass reports as true heading
            nmea->write(gyro::cli::nmea::hdt(heading));
            nmea->write(gyro::cli::nmea::ths(heading, 'S'));
            nmea->write(gyro::cli::nmea::rot(rot * 180 / std::numbers::pi * 60));
          }
          if (!((on_grid && k % plan.csv_every == 0) || t == o.t_end)) {
            progress.update(t);
            return go_on();
          }
          const auto ob = gyro::horizon_observables(b, x);
          const auto [m_norm, m_hr] = compass.monitors(x);
          const gyro::GeoPoint where = gyro::geographic_position(E, t, b.r1);
          const double lat = where.latitude * 180 / std::numbers::pi, lon = where.longitude * 180 / std::numbers::pi;
          csv.row({t, ob.tilt_n, ob.tilt_e, ob.azimuth_error, lat, lon, m_norm, m_hr, gyro::heading_deg(hd.indicated),
                   gyro::heading_deg(hd.true_heading), gyro::signed_deg(hd.error), gyro::signed_deg(hd.speed_error)});
          max_heading_error = std::max(max_heading_error, std::abs(hd.error));
          max_corrected = std::max(max_corrected, std::abs(gyro::wrap_pi(hd.error - hd.speed_error)));
          last_heading = hd;
          max_tilt = std::max(max_tilt, std::hypot(ob.tilt_n, ob.tilt_e));
          max_az = std::max(max_az, std::abs(ob.azimuth_error));
          max_norm = std::max(max_norm, std::abs(m_norm));
          max_hr = std::max(max_hr, std::abs(m_hr));
          progress.update(t);
          return go_on();
        },
        hopt, checkpointing ? &sched : nullptr);
  } catch (const gyro::cli::Interrupted&) {
    // stopped inside a step: the rows up to the last output are kept (stopped, below)
  } catch (const gyro::SolverError&) {
    progress.finish();
    if (nmea) nmea->flush();
    std::cerr << "gyro horizon: run stopped at t = " << t_last << " s; " << csv.rows() << " complete rows written\n";
    throw;
  }
  progress.finish();
  csv.close();  // checked before the summary: an I/O error is exit 4, never a "completed" summary
  if (nmea) nmea->close();
  const double wall = checkpointing ? checkpointer.wall_seconds()
                                    : std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const bool stopped = gyro::cli::interrupted() && t_last < o.t_end;

  const double phi = deg(o.latitude_deg);
  gyro::cli::Summary s;
  s.add("model", "gyrohorizoncompass (seed 002, eqs. 1.2, 4.1, 6.1)");
  if (E.ellipsoidal()) s.add("earth", o.earth);  // the sphere's summary keeps its keys (the Python package's too)
  s.add("route", o.route);
  s.add("manoeuvre", o.manoeuvre);
  s.add("delta [rad]", o.delta);
  s.add("start", o.tilt0_arcmin != 0 ? std::string("tilted") : o.start);
  s.add("t_end [s]", t_last);
  s.add("max |tilt| [rad]", max_tilt);
  s.add("max |azimuth error| [rad]", max_az);
  s.add("indicated heading at end [deg]", gyro::heading_deg(last_heading.indicated));
  s.add("true heading at end [deg]", gyro::heading_deg(last_heading.true_heading));
  s.add("heading error at end [deg]", gyro::signed_deg(last_heading.error));
  s.add("speed error at end [deg]", gyro::signed_deg(last_heading.speed_error));
  s.add("max |heading error| [deg]", gyro::signed_deg(max_heading_error));
  s.add("max |heading error - speed error| [deg]", gyro::signed_deg(max_corrected));
  s.add("max ||r| - 1|", max_norm);
  s.add("max |H.r|/|H|", max_hr);
  s.add("schuler period [min]", E.ellipsoidal() ? E.schuler_period(phi) / 60 : gyro::schuler_period(E) / 60);
  if (std::sin(phi) != 0)
    s.add("pulsation period (6.6) at start [h]", gyro::imbalance_pulsation_period(E, phi, o.delta) / 3600);
  s.add("rows written", csv.rows());
  if (!o.helm.empty()) s.add("helm", o.helm);
  if (!o.trajectory.empty()) {
    s.add("trajectory", o.trajectory);
    s.add("trajectory fixes", long(track.fixes));
    s.add("trajectory bad lines", long(track.bad_lines));
    s.add("track smoothing time [s]", o.track_smoothing);
    s.add("track knot spacing [s]", track.knot_spacing);
    s.add("track fit rms residual [m]", track.rms_residual);
    const auto& a = track.agreement;
    if (a.sog_count) s.add("track sog - logged sog rms [m/s]", a.sog_rms);
    if (a.cog_count) s.add("track cog - logged cog rms [deg]", a.cog_rms * 180 / std::numbers::pi);
    if (a.heading_count) s.add("logged heading - track cog rms [deg]", a.heading_rms * 180 / std::numbers::pi);
  }
  if (nmea) {
    s.add("nmea rate [Hz]", o.nmea_rate);
    s.add("nmea sentences written", nmea->sentences());
    if (nmea->udp()) s.add("nmea datagrams refused", nmea->refused());
  }
  if (resumed) s.add("resumed at t [s]", resumed->t);
  if (!o.checkpoint.path.empty()) s.add("checkpoints written", checkpointer.written());
  s.add("wall time [s]", wall);
  if (stopped) std::cerr << "gyro horizon: interrupted at t = " << t_last << " s\n";
  return gyro::cli::finish_run("horizon", s, stopped, o.summary);
}

const bool registered = gyro::cli::register_command(
    {"horizon", "the gyrohorizoncompass on a manoeuvring ship (seed 002); --estimate-delta FILE inverts (6.6)",
     [](CLI::App& sub) -> gyro::cli::RunFn {
       auto o = std::make_shared<Options>();
       auto* latitude =
           sub.add_option("--latitude-deg", o->latitude_deg, "start latitude [deg], |.| < 90")->capture_default_str();
       sub.add_option("--longitude-deg", o->longitude_deg, "start longitude [deg]")->capture_default_str();
       sub.add_option("--speed", o->speed, "ship speed over ground [m/s] (0: at rest)")->capture_default_str();
       sub.add_option("--course-deg", o->course_deg, "course [deg from north, clockwise]")->capture_default_str();
       sub.add_option("--earth", o->earth,
                      "sphere (the papers' R = 6371 km, g = 9.81) or wgs84 (the ellipsoid, Somigliana gravity; "
                      "manoeuvres none, speed-change, turn on rhumb lines)")
           ->check(CLI::IsMember({"sphere", "wgs84"}))
           ->capture_default_str();
       sub.add_option("--route", o->route, "rhumb or great-circle")
           ->check(CLI::IsMember({"rhumb", "great-circle"}))
           ->capture_default_str();
       sub.add_option("--manoeuvre", o->manoeuvre, "none, speed-change, turn or circulation")
           ->check(CLI::IsMember({"none", "speed-change", "turn", "circulation"}))
           ->capture_default_str();
       sub.add_option("--manoeuvre-start", o->manoeuvre_start, "start of the speed change or turn [s]")
           ->capture_default_str();
       sub.add_option("--speed-final", o->speed_final, "speed after the speed change [m/s]")->capture_default_str();
       sub.add_option("--manoeuvre-duration", o->manoeuvre_duration, "duration of the speed change [s]")
           ->capture_default_str();
       sub.add_option("--turn-angle-deg", o->turn_angle_deg, "turn angle [deg] (> 0: to starboard)")
           ->capture_default_str();
       sub.add_option("--turn-rate-deg-s", o->turn_rate_deg_s,
                      "turn rate of a turn or circulation [deg/s] "
                      "(circulation: > 0 clockwise)")
           ->capture_default_str();
       sub.add_option("--delta", o->delta, "generalized imbalance delta (6.3) [rad]")->capture_default_str();
       sub.add_option("--detuning", o->detuning, "relative error of the rate H/(amR) about H")->capture_default_str();
       sub.add_option("--tilt0-arcmin", o->tilt0_arcmin, "initial tilt of the compass vertical [arcmin]")
           ->capture_default_str();
       sub.add_option("--tilt0-azimuth-deg", o->tilt0_azimuth_deg, "direction of the initial tilt [deg from north]")
           ->capture_default_str();
       sub.add_option("--start", o->start, "ideal: the exact start (1.5); steady: the imbalanced quasi-steady state")
           ->capture_default_str();
       auto* t_end = sub.add_option("--t-end", o->t_end, "end time [s] (with --trajectory: its last fix)")
                         ->capture_default_str();
       sub.add_option("--dt-out", o->dt_out, "output interval [s]")->capture_default_str();
       sub.add_option("--rtol", o->rtol, "relative tolerance of DOP853")->capture_default_str();
       sub.add_option("--out", o->out,
                      "CSV t,tilt_n,tilt_e,azimuth_error,...,indicated_heading_deg,... [s, rad, deg] (- = stdout)")
           ->capture_default_str();
       sub.add_option("--summary", o->summary, "write the summary as JSON");
       gyro::cli::add_checkpoint_options(sub, o->checkpoint);
       sub.add_option("--nmea", o->nmea,
                      "write NMEA 0183 $HEHDT, $HETHS (mode S) and $HEROT of the indicated heading to FILE (- = stdout, "
                      "then --out must be a file) or to udp://A.B.C.D:PORT, a datagram per sentence");
       auto* nmea_rate = sub.add_option("--nmea-rate", o->nmea_rate,
                                        "NMEA sentences per second [Hz], at t = k/rate; 1/rate must divide --dt-out or "
                                        "be a whole multiple of it")
                             ->capture_default_str();
       sub.add_option("--helm", o->helm,
                      "a commanded route: CSV t,speed,course_deg [s, m/s, deg], one helm order a row, from --speed and "
                      "--course-deg (models/helm.hpp)");
       sub.add_option("--helm-smoothing-s", o->helm_smoothing, "each helm order is a linear ramp over this time [s]")
           ->capture_default_str();
       sub.add_option("--trajectory", o->trajectory,
                      "replay a logged track: a CSV (t,lat_deg,lon_deg[,heading_deg,sog_mps,cog_deg]) or an NMEA 0183 "
                      "log (GGA/RMC/VTG/HDT/THS), smoothed by a quintic spline; t-end defaults to its last fix");
       sub.add_option("--track-smoothing-s", o->track_smoothing,
                      "smoothing time tau of --trajectory [s]: motions slower than 1/tau rad/s pass, faster noise is "
                      "suppressed (response ~ 1/(1 + (omega tau)^6))")
           ->capture_default_str();
       sub.add_option("--track-max-gap-s", o->track_max_gap, "the longest gap between fixes of --trajectory [s]")
           ->capture_default_str();
       sub.add_option("--estimate-delta", o->estimate_delta,
                      "estimate delta from a fixed-base CSV record with columns t, azimuth_error (and "
                      "latitude_deg, longitude_deg, or give --latitude-deg); prints delta and its uncertainty");
       return [o, nmea_rate, t_end, latitude] {
         o->nmea_rate_given = nmea_rate->count() > 0;
         o->t_end_given = t_end->count() > 0;
         o->latitude_given = latitude->count() > 0;
         return run(*o);
       };
     }});

}  // namespace
