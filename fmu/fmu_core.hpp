#pragma once
/// @file
/// The shared core of gyro's FMI 2.0 Co-Simulation FMUs: one instance type over an FMU description F, the
/// FMI state machine, get/set through F's variable table, FMU states (get/set/serialize), and the C entry
/// points (GYRO_FMU(F) at the end of each FMU's .cpp). The integrator is gyro's Dop853Integrator.
///
/// What F provides besides its table (fmu_variables.hpp); fmu/cardan.cpp is the example, docs/fmu.md the guide:
///   using Model = ...;                                          // an OdeModel
///   static constexpr std::string_view kModelIdentifier, kModelName, kDescription;
///   static constexpr DefaultExperiment kDefaultExperiment;
///   static Setup<Model> setup(Data& d);          // model, x0 and options from the parameters; throws InvalidParameter
///                                                 // (or setup(Data& d, double t0): t0 is the start time)
///   static void outputs(const Model& m, double t, const State& x, Data& d);   // the outputs at (t, x)
/// and, when the table has input variables (the model then has gyro::HasInputs inputs), the input hook
///   static void on_step(Data& d, Integrator& in, double t, double h, bool inputs_changed);
/// called by every fmi2DoStep at the communication point t = in.time() before the step to t + h, with the input
/// variables as the master set them; inputs_changed: one differs from the previous step. It turns them into the
/// model's inputs (in.set_inputs(...), which restarts the integrator at t) and may throw InvalidParameter.
/// Optionally F also provides the advance over a step (the default: stop time t + h, advance_to(t + h)):
///   static typename Model::State advance(Integrator& in, double t_next);
///
/// No C++ exception leaves an entry point: each one catches everything, logs "fmi2Xxx: <what>" through the
/// environment's logger (for bad parameters gyro's own InvalidParameter text, which names the parameter and the
/// value) and returns fmi2Error; the instance is then in the state `error` until fmi2Reset or fmi2SetFMUstate.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "fmi2Functions.h"
#include "fmu_variables.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::fmu {

/// What F::setup returns: the model, its initial state and the integrator's options.
template <class Model>
struct Setup {
  Model model;
  typename Model::State x0;
  Dop853Options options;
};

/// The DefaultExperiment of modelDescription.xml.
struct DefaultExperiment {
  double start, stop, step;
};

/// The FMI 2.0 Co-Simulation states (the names are the standard's).
enum class Phase : std::int32_t { instantiated, initialization_mode, step_complete, terminated, error };
inline const char* to_string(Phase p) {
  constexpr const char* s[] = {"instantiated", "initializationMode", "stepComplete", "terminated", "error"};
  return s[static_cast<int>(p)];
}

/// A call the state machine does not allow, or an argument that names nothing: the message is complete.
struct CallError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The GUID of F: FNV-1a hashes of everything in its interface, so that the .so (fmi2Instantiate checks it)
/// and modelDescription.xml agree, and any change to the table changes it.
template <class F>
std::string guid() {
  std::uint64_t h1 = 1469598103934665603ull, h2 = 0x84222325cbf29ce4ull;
  const auto mix = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h1 = (h1 ^ c[i]) * 1099511628211ull;
      h2 = (h2 ^ c[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
  };
  const auto str = [&](std::string_view s) { mix(s.data(), s.size()), mix("\0", 1); };
  str(F::kModelIdentifier);
  for (const auto& v : F::kVariables) {
    str(v.name), str(v.unit), str(v.declared_type);
    const int k[] = {static_cast<int>(v.vr), static_cast<int>(v.type), static_cast<int>(v.causality),
                     static_cast<int>(v.variability), static_cast<int>(v.initial)};
    mix(k, sizeof k), mix(&v.start, sizeof v.start);
  }
  for (const auto& e : F::kEnumerations)
    for (std::size_t i = 0; i < e.count; ++i) str(e.items[i].name), mix(&e.items[i].value, sizeof(int));
  char buf[40];
  std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(h1 >> 32),
                static_cast<unsigned>((h1 >> 16) & 0xffff), static_cast<unsigned>(h1 & 0xffff),
                static_cast<unsigned>(h2 >> 48), static_cast<unsigned long long>(h2 & 0xffffffffffffull));
  return buf;
}

template <class F>
constexpr bool has_inputs() {
  for (const auto& v : F::kVariables)
    if (v.causality == Causality::input) return true;
  return false;
}

/// One FMU instance, created by fmi2Instantiate.
template <class F>
class Instance {
 public:
  using Model = typename F::Model;
  using Data = typename F::Data;
  using Integrator = Dop853Integrator<Model>;
  static_assert(std::is_trivially_copyable_v<Data>, "F::Data is saved and restored as bytes");
  static_assert(well_formed(F::kVariables, F::kEnumerations, F::kUnits), "F's variable table is not well formed");
  static constexpr bool kHasInputs = has_inputs<F>();

  Instance(std::string name, const fmi2CallbackFunctions& cb, bool logging_on)
      : name_(std::move(name)), cb_(cb), logging_on_(logging_on) {
    reset();
  }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  /// Logs an error of `fn` and enters the state `error` (never throws: it runs in the entry points' handlers).
  void fail(const char* fn, const char* what) noexcept {
    phase_ = Phase::error;
    try {
      log(fmi2Error, "logStatusError", fn ? std::string(fn) + ": " + what : std::string(what));
    } catch (...) {  // no memory for the message: the status still says fmi2Error
    }
  }
  /// The message goes as the format itself, '%' doubled: an importer that cannot expand C varargs (fmpy's
  /// Python loggers receive the bare format) still reads the text.
  void log(fmi2Status status, const char* category, const std::string& msg) const {
    if (!cb_.logger || !(logging_on_ || status >= fmi2Warning)) return;
    std::string format;
    for (char c : msg) format += c == '%' ? std::string("%%") : std::string(1, c);
    cb_.logger(cb_.componentEnvironment, name_.c_str(), status, category, format.c_str());
  }
  void set_logging(bool on) { logging_on_ = on; }

  /// Throws CallError unless the instance is in one of `allowed`.
  void require(const char* fn, std::initializer_list<Phase> allowed) const {
    if (std::find(allowed.begin(), allowed.end(), phase_) != allowed.end()) return;
    std::string list;
    for (Phase p : allowed) list += std::string(list.empty() ? "" : ", ") + to_string(p);
    throw CallError(std::string(fn) + ": not allowed in state " + to_string(phase_) + " (allowed in: " + list + ")");
  }

  // --- the life cycle ---
  void reset() {
    data_ = Data{};
    for (const auto& v : F::kVariables) {
      if (v.type == Type::real)
        data_.*v.real = v.start;
      else
        data_.*v.integer = static_cast<int>(v.start);
    }
    last_inputs_ = data_;
    integrator_.reset();
    phase_ = Phase::instantiated;
    t_start_ = time_ = 0;
    stop_defined_ = false;
    stop_ = std::numeric_limits<double>::infinity();
  }
  void setup_experiment(bool stop_defined, double t_start, double stop) {
    require("fmi2SetupExperiment", {Phase::instantiated});
    detail::require_finite("startTime", t_start);
    if (stop_defined) {
      detail::require_finite("stopTime", stop);
      if (!(stop >= t_start))
        throw InvalidParameter("stopTime", "a time >= startTime " + detail::format_value(t_start),
                               detail::format_value(stop));
    }
    t_start_ = time_ = t_start;
    stop_defined_ = stop_defined;
    stop_ = stop_defined ? stop : std::numeric_limits<double>::infinity();
  }
  void enter_initialization() {
    require("fmi2EnterInitializationMode", {Phase::instantiated});
    phase_ = Phase::initialization_mode;
  }
  void exit_initialization() {
    require("fmi2ExitInitializationMode", {Phase::initialization_mode});
    auto s = setup(data_, t_start_);  // the model starts with the inputs' start values
    integrator_.emplace(std::move(s.model), s.options);
    integrator_->reset(t_start_, s.x0);
    if (stop_defined_ && !kHasInputs) integrator_->set_stop_time(stop_);  // with inputs: per step (do_step)
    time_ = t_start_;
    F::outputs(integrator_->model(), time_, s.x0, data_);
    last_inputs_ = data_;
    phase_ = Phase::step_complete;
  }
  void terminate() {
    require("fmi2Terminate", {Phase::step_complete});
    phase_ = Phase::terminated;
  }

  /// One communication step [t, t + h]. Without inputs the integrator runs on to the experiment's stop time and
  /// t + h is read from its dense output: N steps of h take the same integration steps, and give the same
  /// numbers, as one step of N h. With inputs every step ends at t + h (inputs are constant over a step).
  void do_step(double t, double h) {
    require("fmi2DoStep", {Phase::step_complete});
    if (!std::isfinite(t) || !(h >= 0 && std::isfinite(h)))
      throw CallError("fmi2DoStep: expected a finite currentCommunicationPoint and communicationStepSize >= 0, got " +
                      detail::format_value(t) + " and " + detail::format_value(h));
    // A master that forms t as start + k dt may differ from the FMU's t_prev + h_prev by an ulp or so; 1e-12
    // relative accepts that and nothing a real mismatch would give.
    const double tol = 1e-12 * std::max({1.0, std::abs(t), std::abs(time_)});
    if (std::abs(t - time_) > tol)
      throw CallError("fmi2DoStep: currentCommunicationPoint " + detail::format_value(t) + " is not the FMU's time " +
                      detail::format_value(time_));
    double target = t + h;
    if (target > stop_) {
      if (target - stop_ > tol)
        throw CallError("fmi2DoStep: the step to t = " + detail::format_value(target) + " passes the stop time " +
                        detail::format_value(stop_) + " of fmi2SetupExperiment");
      target = stop_;
    }
    target = std::max(target, time_);
    typename Model::State x;
    if constexpr (kHasInputs) {
      static_assert(HasInputs<Model>, "an FMU with input variables needs a model with inputs (gyro::HasInputs)");
      bool changed = false;
      for (const auto& v : F::kVariables)
        if (v.causality == Causality::input)
          changed = changed || (v.type == Type::real ? !(data_.*v.real == last_inputs_.*v.real)
                                                     : data_.*v.integer != last_inputs_.*v.integer);
      F::on_step(data_, *integrator_, time_, target - time_, changed);
      last_inputs_ = data_;
    }
    if constexpr (requires { F::advance(*integrator_, target); }) {
      x = F::advance(*integrator_, target);
    } else {
      // with inputs no step may cross t + h: the master may change them there
      if (kHasInputs && target > integrator_->time()) integrator_->set_stop_time(target);
      x = integrator_->advance_to(target);
    }
    time_ = target;
    F::outputs(integrator_->model(), time_, x, data_);
  }

  // --- variables ---
  template <class T>
  void get(const char* fn, Type type, const fmi2ValueReference vr[], std::size_t n, T value[]) {
    require(fn, {Phase::initialization_mode, Phase::step_complete, Phase::terminated, Phase::error});
    if (n > 0 && (vr == nullptr || value == nullptr)) throw CallError(std::string(fn) + ": null array");
    if (phase_ == Phase::initialization_mode) refresh_initial_outputs();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& v = find(fn, vr[i], type);
      if constexpr (std::is_same_v<T, fmi2Real>)
        value[i] = data_.*v.real;
      else
        value[i] = data_.*v.integer;
    }
  }
  template <class T>
  void set(const char* fn, Type type, const fmi2ValueReference vr[], std::size_t n, const T value[]) {
    require(fn, {Phase::instantiated, Phase::initialization_mode, Phase::step_complete});
    if (n > 0 && (vr == nullptr || value == nullptr)) throw CallError(std::string(fn) + ": null array");
    // every reference is checked before any value is stored: a failed call changes nothing
    for (std::size_t i = 0; i < n; ++i) check_settable(fn, find(fn, vr[i], type), value[i]);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& v = find(fn, vr[i], type);
      if constexpr (std::is_same_v<T, fmi2Real>)
        data_.*v.real = value[i];
      else
        data_.*v.integer = v.type == Type::boolean ? (value[i] != 0) : value[i];
    }
  }
  /// The variable of `vr` among those of the base type `type` (Integer calls also address enumerations).
  const Variable<Data>& find(const char* fn, fmi2ValueReference vr, Type type) const {
    for (const auto& v : F::kVariables)
      if (v.vr == vr && (v.type == type || (type == Type::integer && v.type == Type::enumeration))) return v;
    throw CallError(std::string(fn) + ": no " + std::string(to_string(type)) +
                    (type == Type::integer ? " or Enumeration" : "") + " variable has value reference " +
                    std::to_string(vr));
  }

  // --- FMU states ---
  /// Everything a continuation needs: the phase, the values, the times and the integrator's save() bytes.
  struct State {
    Phase phase;
    Data data, last_inputs;
    double t_start, time, stop;
    bool stop_defined;
    std::vector<unsigned char> integrator;
  };
  State save() const {
    return {phase_, data_, last_inputs_,  t_start_,
            time_,  stop_, stop_defined_, integrator_ ? integrator_->save() : std::vector<unsigned char>{}};
  }
  void restore(const State& s) {
    // the model is rebuilt from the saved parameters, then the integrator continues from its bytes (which
    // carry the model's inputs)
    std::optional<Integrator> in;
    if (!s.integrator.empty()) {
      Data d = s.data;
      auto st = setup(d, s.t_start);
      in.emplace(std::move(st.model), st.options);
      in->restore(s.integrator);
    }
    data_ = s.data;
    last_inputs_ = s.last_inputs;
    integrator_ = std::move(in);
    phase_ = s.phase;
    t_start_ = s.t_start, time_ = s.time, stop_ = s.stop, stop_defined_ = s.stop_defined;
  }
  static constexpr char kStateMagic[8] = {'g', 'y', 'r', 'o', 'F', 'M', 'U', '2'};
  static std::vector<char> serialize(const State& s) {
    std::vector<char> out;
    const auto put = [&](const void* p, std::size_t n) {
      out.insert(out.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
    };
    const std::string id = guid<F>();
    const std::uint64_t data_size = sizeof(Data), n = s.integrator.size();
    put(kStateMagic, sizeof kStateMagic);
    put(id.data(), id.size());
    put(&data_size, sizeof data_size);
    put(&s.phase, sizeof s.phase);
    put(&s.data, sizeof s.data);
    put(&s.last_inputs, sizeof s.last_inputs);
    for (const double* v : {&s.t_start, &s.time, &s.stop}) put(v, sizeof *v);
    put(&s.stop_defined, sizeof s.stop_defined);
    put(&n, sizeof n);
    put(s.integrator.data(), s.integrator.size());
    return out;
  }
  static State deserialize(const char* bytes, std::size_t size) {
    std::size_t at = 0;
    const auto get = [&](void* p, std::size_t n) {
      if (at + n > size)
        throw CallError("fmi2DeSerializeFMUstate: " + std::to_string(size) + " bytes are a truncated FMU state");
      std::memcpy(p, bytes + at, n);
      at += n;
    };
    const std::string id = guid<F>();
    char magic[sizeof kStateMagic];
    std::string got(id.size(), '\0');
    std::uint64_t data_size = 0, n = 0;
    get(magic, sizeof magic);
    get(got.data(), got.size());
    get(&data_size, sizeof data_size);
    if (std::memcmp(magic, kStateMagic, sizeof magic) != 0 || got != id || data_size != sizeof(Data))
      throw CallError("fmi2DeSerializeFMUstate: the bytes are not a serialized state of " +
                      std::string(F::kModelIdentifier) + " " + id);
    State s{};
    get(&s.phase, sizeof s.phase);
    if (static_cast<int>(s.phase) < 0 || s.phase > Phase::error)
      throw CallError("fmi2DeSerializeFMUstate: the bytes hold no valid FMU phase");
    get(&s.data, sizeof s.data);
    get(&s.last_inputs, sizeof s.last_inputs);
    for (double* v : {&s.t_start, &s.time, &s.stop}) get(v, sizeof *v);
    get(&s.stop_defined, sizeof s.stop_defined);
    get(&n, sizeof n);
    if (n > size - std::min(size, at))
      throw CallError("fmi2DeSerializeFMUstate: " + std::to_string(size) + " bytes are a truncated FMU state");
    s.integrator.resize(static_cast<std::size_t>(n));
    get(s.integrator.data(), s.integrator.size());
    if (at != size) throw CallError("fmi2DeSerializeFMUstate: trailing bytes after the FMU state");
    return s;
  }

  Phase phase() const { return phase_; }
  double time() const { return time_; }

 private:
  /// FMI 2.0: in Instantiated and InitializationMode, variables with initial exact or approx and inputs may be
  /// set; after initialization, inputs and tunable parameters.
  template <class T>
  void check_settable(const char* fn, const Variable<Data>& v, T value) const {
    const auto who = [&] {
      return std::string(fn) + ": " + std::string(v.name) + " (value reference " + std::to_string(v.vr) + ")";
    };
    const bool before = phase_ != Phase::step_complete;
    const bool ok =
        before ? (v.variability != Variability::constant &&
                  (v.initial == Initial::exact || v.initial == Initial::approx || v.causality == Causality::input))
               : (v.causality == Causality::input ||
                  (v.causality == Causality::parameter && v.variability == Variability::tunable));
    if (!ok) {
      if (v.causality == Causality::parameter)
        throw CallError(who() + " is a fixed parameter: set it before fmi2ExitInitializationMode");
      throw CallError(who() + " is " + (v.causality == Causality::output ? "an output" : "not settable") +
                      " and cannot be set");
    }
    if constexpr (!std::is_same_v<T, fmi2Real>) {
      if (v.type == Type::enumeration) {
        for (const auto& e : F::kEnumerations)
          if (e.name == v.declared_type) {
            std::string names;
            for (std::size_t i = 0; i < e.count; ++i) {
              if (e.items[i].value == value) return;
              names += std::string(i == 0             ? ""
                                   : i + 1 == e.count ? " or "
                                                      : ", ") +
                       std::string(e.items[i].name) + " (" + std::to_string(e.items[i].value) + ")";
            }
            throw InvalidParameter(v.name, names, std::to_string(value));
          }
      }
    }
  }

  static Setup<Model> setup(Data& d, double t0) {
    if constexpr (requires { F::setup(d, t0); })
      return F::setup(d, t0);
    else
      return F::setup(d);
  }
  /// In initialization mode the outputs are those the current parameters give at the start time.
  void refresh_initial_outputs() {
    auto s = setup(data_, t_start_);
    F::outputs(s.model, t_start_, s.x0, data_);
  }

  std::string name_;
  fmi2CallbackFunctions cb_;
  bool logging_on_;
  Phase phase_ = Phase::instantiated;
  Data data_{}, last_inputs_{};
  double t_start_ = 0, time_ = 0, stop_ = 0;
  bool stop_defined_ = false;
  std::optional<Integrator> integrator_;
};

/// Runs `body` for the instance `c`; every exception becomes a logged fmi2Error.
template <class F, class Body>
fmi2Status guarded(fmi2Component c, const char* fn, Body&& body) noexcept {
  if (c == nullptr) return fmi2Error;
  auto& in = *static_cast<Instance<F>*>(c);
  try {
    body(in);
    return fmi2OK;
  } catch (const CallError& e) {
    in.fail(nullptr, e.what());  // names the function already
  } catch (const std::exception& e) {
    in.fail(fn, e.what());
  } catch (...) {
    in.fail(fn, "unknown exception");
  }
  return fmi2Error;
}

}  // namespace gyro::fmu
