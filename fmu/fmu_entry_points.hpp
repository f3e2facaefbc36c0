#pragma once
/// @file
/// The FMI 2.0 common and Co-Simulation functions of one FMU, defined by GYRO_FMU(F) at the end of its .cpp.
/// Built with -DGYRO_FMU_GENERATOR the same .cpp becomes instead the program that writes its
/// modelDescription.xml (model_description.hpp), so both read the one variable table.

#include <cstring>
#include <string>

#include "fmu_core.hpp"

namespace gyro::fmu {

/// The log categories of modelDescription.xml; errors are logged whatever fmi2SetDebugLogging says.
inline constexpr std::array<std::string_view, 1> kLogCategories{"logStatusError"};
inline constexpr std::array<std::string_view, 1> kLogCategoryDescriptions{
    "calls that return fmi2Error: the function, the culprit and why"};

template <class F>
struct Api {
  using In = Instance<F>;
  using State = typename In::State;

  static fmi2Component instantiate(fmi2String name, fmi2Type type, fmi2String guid_arg, const fmi2CallbackFunctions* cb,
                                   fmi2Boolean logging_on) noexcept {
    const auto refuse = [&](const std::string& why) -> fmi2Component {
      if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, name ? name : "", fmi2Error, "logStatusError", "%s",
                   ("fmi2Instantiate: " + why).c_str());
      return nullptr;
    };
    try {
      if (cb == nullptr) return nullptr;
      if (name == nullptr || *name == '\0') return refuse("instanceName must be a non-empty string");
      if (type != fmi2CoSimulation)
        return refuse(std::string(F::kModelIdentifier) + " is a Co-Simulation FMU only (fmuType = fmi2CoSimulation)");
      const std::string id = guid<F>();
      if (guid_arg == nullptr || id != guid_arg)
        return refuse("fmuGUID " + std::string(guid_arg ? guid_arg : "(null)") + " is not this FMU's " + id +
                      " (a modelDescription.xml of another build?)");
      return new In(name, *cb, logging_on != fmi2False);
    } catch (const std::exception& e) {
      return refuse(e.what());
    } catch (...) {
      return refuse("unknown exception");
    }
  }
  static void free_instance(fmi2Component c) noexcept { delete static_cast<In*>(c); }

  static fmi2Status set_debug_logging(fmi2Component c, fmi2Boolean on, std::size_t n,
                                      const fmi2String cats[]) noexcept {
    return guarded<F>(c, "fmi2SetDebugLogging", [&](In& in) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::string_view cat = cats && cats[i] ? cats[i] : "";
        if (std::find(kLogCategories.begin(), kLogCategories.end(), cat) == kLogCategories.end())
          throw CallError("fmi2SetDebugLogging: unknown log category '" + std::string(cat) +
                          "' (known: logStatusError)");
      }
      in.set_logging(on != fmi2False);
    });
  }
  static fmi2Status setup_experiment(fmi2Component c, fmi2Boolean /*tolerance_defined*/, fmi2Real /*tolerance*/,
                                     fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) noexcept {
    // the tolerance of the experiment is not used: the FMU's rtol and atol parameters set the integrator's
    return guarded<F>(c, "fmi2SetupExperiment",
                      [&](In& in) { in.setup_experiment(stop_defined != fmi2False, start, stop); });
  }
  static fmi2Status enter_initialization(fmi2Component c) noexcept {
    return guarded<F>(c, "fmi2EnterInitializationMode", [](In& in) { in.enter_initialization(); });
  }
  static fmi2Status exit_initialization(fmi2Component c) noexcept {
    return guarded<F>(c, "fmi2ExitInitializationMode", [](In& in) { in.exit_initialization(); });
  }
  static fmi2Status terminate(fmi2Component c) noexcept {
    return guarded<F>(c, "fmi2Terminate", [](In& in) { in.terminate(); });
  }
  static fmi2Status reset(fmi2Component c) noexcept {
    return guarded<F>(c, "fmi2Reset", [](In& in) { in.reset(); });
  }
  static fmi2Status do_step(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean) noexcept {
    return guarded<F>(c, "fmi2DoStep", [&](In& in) { in.do_step(t, h); });
  }

  template <class T>
  static fmi2Status get(fmi2Component c, const char* fn, Type type, const fmi2ValueReference vr[], std::size_t n,
                        T v[]) noexcept {
    return guarded<F>(c, fn, [&](In& in) { in.get(fn, type, vr, n, v); });
  }
  template <class T>
  static fmi2Status set(fmi2Component c, const char* fn, Type type, const fmi2ValueReference vr[], std::size_t n,
                        const T v[]) noexcept {
    return guarded<F>(c, fn, [&](In& in) { in.set(fn, type, vr, n, v); });
  }
  /// No String variables: any value reference is unknown.
  static fmi2Status strings(fmi2Component c, const char* fn, const fmi2ValueReference vr[], std::size_t n) noexcept {
    return guarded<F>(c, fn, [&](In&) {
      if (n > 0)
        throw CallError(std::string(fn) + ": no String variable has value reference " +
                        (vr ? std::to_string(vr[0]) : std::string("(null)")));
    });
  }

  static fmi2Status get_state(fmi2Component c, fmi2FMUstate* s) noexcept {
    return guarded<F>(c, "fmi2GetFMUstate", [&](In& in) {
      in.require("fmi2GetFMUstate",
                 {Phase::instantiated, Phase::initialization_mode, Phase::step_complete, Phase::terminated});
      if (s == nullptr) throw CallError("fmi2GetFMUstate: FMUstate is a null pointer");
      if (*s != nullptr)
        *static_cast<State*>(*s) = in.save();  // the master hands back a state of ours to overwrite
      else
        *s = new State(in.save());
    });
  }
  static fmi2Status set_state(fmi2Component c, fmi2FMUstate s) noexcept {
    return guarded<F>(c, "fmi2SetFMUstate", [&](In& in) {
      in.require("fmi2SetFMUstate", {Phase::instantiated, Phase::initialization_mode, Phase::step_complete,
                                     Phase::terminated, Phase::error});
      if (s == nullptr) throw CallError("fmi2SetFMUstate: FMUstate is a null pointer");
      in.restore(*static_cast<const State*>(s));
    });
  }
  static fmi2Status free_state(fmi2Component c, fmi2FMUstate* s) noexcept {
    return guarded<F>(c, "fmi2FreeFMUstate", [&](In&) {
      if (s == nullptr) return;
      delete static_cast<State*>(*s);
      *s = nullptr;
    });
  }
  static fmi2Status state_size(fmi2Component c, fmi2FMUstate s, std::size_t* size) noexcept {
    return guarded<F>(c, "fmi2SerializedFMUstateSize", [&](In&) {
      if (s == nullptr || size == nullptr) throw CallError("fmi2SerializedFMUstateSize: null argument");
      *size = In::serialize(*static_cast<const State*>(s)).size();
    });
  }
  static fmi2Status serialize(fmi2Component c, fmi2FMUstate s, fmi2Byte bytes[], std::size_t size) noexcept {
    return guarded<F>(c, "fmi2SerializeFMUstate", [&](In&) {
      if (s == nullptr || bytes == nullptr) throw CallError("fmi2SerializeFMUstate: null argument");
      const auto b = In::serialize(*static_cast<const State*>(s));
      if (b.size() != size)
        throw CallError("fmi2SerializeFMUstate: size " + std::to_string(size) +
                        " is not fmi2SerializedFMUstateSize's " + std::to_string(b.size()));
      std::memcpy(bytes, b.data(), b.size());
    });
  }
  static fmi2Status deserialize(fmi2Component c, const fmi2Byte bytes[], std::size_t size, fmi2FMUstate* s) noexcept {
    return guarded<F>(c, "fmi2DeSerializeFMUstate", [&](In&) {
      if (bytes == nullptr || s == nullptr) throw CallError("fmi2DeSerializeFMUstate: null argument");
      *s = new State(In::deserialize(bytes, size));
    });
  }

  static fmi2Status unsupported(fmi2Component c, const char* fn, const char* why) noexcept {
    return guarded<F>(c, fn, [&](In&) { throw CallError(std::string(fn) + ": " + why); });
  }
  /// Status queries: DoStep never returns fmi2Pending, so only the last successful time and "terminated" exist.
  static fmi2Status status_unavailable(fmi2Component c, const char* fn, fmi2StatusKind kind) noexcept {
    if (c == nullptr) return fmi2Error;
    static_cast<In*>(c)->log(fmi2Warning, "logStatusError",
                             std::string(fn) + ": status kind " + std::to_string(static_cast<int>(kind)) +
                                 " is not provided (fmi2DoStep never returns fmi2Pending)");
    return fmi2Discard;
  }
};

}  // namespace gyro::fmu

#define GYRO_FMU_ENTRY_POINTS(F)                                                                                    \
  extern "C" {                                                                                                      \
  const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }                                              \
  const char* fmi2GetVersion(void) { return fmi2Version; }                                                          \
  fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {              \
    return gyro::fmu::Api<F>::set_debug_logging(c, on, n, cats);                                                    \
  }                                                                                                                 \
  fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String,                        \
                                const fmi2CallbackFunctions* cb, fmi2Boolean, fmi2Boolean logging) {                \
    return gyro::fmu::Api<F>::instantiate(name, type, guid, cb, logging);                                           \
  }                                                                                                                 \
  void fmi2FreeInstance(fmi2Component c) { gyro::fmu::Api<F>::free_instance(c); }                                   \
  fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd,        \
                                 fmi2Real stop) {                                                                   \
    return gyro::fmu::Api<F>::setup_experiment(c, td, tol, t0, sd, stop);                                           \
  }                                                                                                                 \
  fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return gyro::fmu::Api<F>::enter_initialization(c); }    \
  fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return gyro::fmu::Api<F>::exit_initialization(c); }      \
  fmi2Status fmi2Terminate(fmi2Component c) { return gyro::fmu::Api<F>::terminate(c); }                             \
  fmi2Status fmi2Reset(fmi2Component c) { return gyro::fmu::Api<F>::reset(c); }                                     \
  fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {                  \
    return gyro::fmu::Api<F>::get(c, "fmi2GetReal", gyro::fmu::Type::real, vr, n, v);                               \
  }                                                                                                                 \
  fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {            \
    return gyro::fmu::Api<F>::get(c, "fmi2GetInteger", gyro::fmu::Type::integer, vr, n, v);                         \
  }                                                                                                                 \
  fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {            \
    return gyro::fmu::Api<F>::get(c, "fmi2GetBoolean", gyro::fmu::Type::boolean, vr, n, v);                         \
  }                                                                                                                 \
  fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String[]) {                \
    return gyro::fmu::Api<F>::strings(c, "fmi2GetString", vr, n);                                                   \
  }                                                                                                                 \
  fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {            \
    return gyro::fmu::Api<F>::set(c, "fmi2SetReal", gyro::fmu::Type::real, vr, n, v);                               \
  }                                                                                                                 \
  fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {      \
    return gyro::fmu::Api<F>::set(c, "fmi2SetInteger", gyro::fmu::Type::integer, vr, n, v);                         \
  }                                                                                                                 \
  fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {      \
    return gyro::fmu::Api<F>::set(c, "fmi2SetBoolean", gyro::fmu::Type::boolean, vr, n, v);                         \
  }                                                                                                                 \
  fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String[]) {          \
    return gyro::fmu::Api<F>::strings(c, "fmi2SetString", vr, n);                                                   \
  }                                                                                                                 \
  fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) { return gyro::fmu::Api<F>::get_state(c, s); }       \
  fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return gyro::fmu::Api<F>::set_state(c, s); }        \
  fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) { return gyro::fmu::Api<F>::free_state(c, s); }     \
  fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* n) {                               \
    return gyro::fmu::Api<F>::state_size(c, s, n);                                                                  \
  }                                                                                                                 \
  fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {                       \
    return gyro::fmu::Api<F>::serialize(c, s, b, n);                                                                \
  }                                                                                                                 \
  fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate* s) {              \
    return gyro::fmu::Api<F>::deserialize(c, b, n, s);                                                              \
  }                                                                                                                 \
  fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,                      \
                                          const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {       \
    return gyro::fmu::Api<F>::unsupported(c, "fmi2GetDirectionalDerivative",                                        \
                                          "not provided "                                                           \
                                          "(providesDirectionalDerivative = false)");                               \
  }                                                                                                                 \
  fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],  \
                                         const fmi2Real[]) {                                                        \
    return gyro::fmu::Api<F>::unsupported(c, "fmi2SetRealInputDerivatives",                                         \
                                          "inputs are not interpolated "                                            \
                                          "(canInterpolateInputs = false)");                                        \
  }                                                                                                                 \
  fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[], \
                                          fmi2Real[]) {                                                             \
    return gyro::fmu::Api<F>::unsupported(c, "fmi2GetRealOutputDerivatives",                                        \
                                          "not provided "                                                           \
                                          "(maxOutputDerivativeOrder = 0)");                                        \
  }                                                                                                                 \
  fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_state_prior) {                  \
    return gyro::fmu::Api<F>::do_step(c, t, h, no_set_state_prior);                                                 \
  }                                                                                                                 \
  fmi2Status fmi2CancelStep(fmi2Component c) {                                                                      \
    return gyro::fmu::Api<F>::unsupported(c, "fmi2CancelStep", "fmi2DoStep never runs asynchronously");             \
  }                                                                                                                 \
  fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status*) {                                  \
    return gyro::fmu::Api<F>::status_unavailable(c, "fmi2GetStatus", s);                                            \
  }                                                                                                                 \
  fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {                              \
    if (c == nullptr || v == nullptr || s != fmi2LastSuccessfulTime)                                                \
      return gyro::fmu::Api<F>::status_unavailable(c, "fmi2GetRealStatus", s);                                      \
    *v = static_cast<gyro::fmu::Instance<F>*>(c)->time();                                                           \
    return fmi2OK;                                                                                                  \
  }                                                                                                                 \
  fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer*) {                          \
    return gyro::fmu::Api<F>::status_unavailable(c, "fmi2GetIntegerStatus", s);                                     \
  }                                                                                                                 \
  fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* v) {                        \
    if (c == nullptr || v == nullptr || s != fmi2Terminated)                                                        \
      return gyro::fmu::Api<F>::status_unavailable(c, "fmi2GetBooleanStatus", s);                                   \
    *v = fmi2False; /* the FMU never asks to end the simulation */                                                  \
    return fmi2OK;                                                                                                  \
  }                                                                                                                 \
  fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String*) {                            \
    return gyro::fmu::Api<F>::status_unavailable(c, "fmi2GetStringStatus", s);                                      \
  }                                                                                                                 \
  }

// The build names the FMU after its file (fmu/<name>.cpp is gyro_<name>): F must say the same.
#ifdef GYRO_FMU_IDENTIFIER
#define GYRO_FMU_CHECK_IDENTIFIER(F)                                          \
  static_assert(F::kModelIdentifier == std::string_view(GYRO_FMU_IDENTIFIER), \
                "kModelIdentifier must be gyro_<name> for fmu/<name>.cpp");
#else
#define GYRO_FMU_CHECK_IDENTIFIER(F)
#endif

#ifdef GYRO_FMU_GENERATOR
#include "model_description.hpp"
#define GYRO_FMU(F)            \
  GYRO_FMU_CHECK_IDENTIFIER(F) \
  int main(int argc, char** argv) { return gyro::fmu::generator_main<F>(argc, argv); }
#else
#define GYRO_FMU(F)            \
  GYRO_FMU_CHECK_IDENTIFIER(F) \
  GYRO_FMU_ENTRY_POINTS(F)
#endif
