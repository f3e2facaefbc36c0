// The FMUs through their C ABI, as a simulation tool sees them: each .so is dlopen'ed from the build tree and its
// value references read from its modelDescription.xml (not from the C++ table, so the two are checked against
// each other). Instances are independent; FMU states continue bit for bit; every bad call returns fmi2Error with
// a logger message that names the culprit, and fmi2Reset then gives a working instance again.

#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fmi2Functions.h"

namespace {

// the entry points the tests call, declared and looked up from one list
#define GYRO_FMI2_FUNCTIONS(X)                                                                                     \
  X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment) X(fmi2EnterInitializationMode)                    \
  X(fmi2ExitInitializationMode) X(fmi2Terminate) X(fmi2Reset) X(fmi2GetReal) X(fmi2SetReal) X(fmi2GetInteger)     \
  X(fmi2SetInteger) X(fmi2DoStep) X(fmi2GetFMUstate) X(fmi2SetFMUstate) X(fmi2FreeFMUstate)                       \
  X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate)

/// One FMU's shared library and what its modelDescription.xml says.
struct Library {
  void* handle = nullptr;
  std::string guid;
  std::map<std::string, fmi2ValueReference> vr;
#define GYRO_FMI2(name) name##TYPE* name = nullptr;
  GYRO_FMI2_FUNCTIONS(GYRO_FMI2)
#undef GYRO_FMI2

  Library(const std::string& so, const std::string& xml_path) {
    handle = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) FAIL("dlopen " << so << ": " << dlerror());
    const auto sym = [&](auto& f, const char* name) {
      f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(dlsym(handle, name));
      if (!f) FAIL(so << " does not export " << name);
    };
#define GYRO_FMI2(name) sym(name, #name);
    GYRO_FMI2_FUNCTIONS(GYRO_FMI2)
#undef GYRO_FMI2
    std::ifstream f(xml_path);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string xml = ss.str();
    std::smatch m;
    REQUIRE(std::regex_search(xml, m, std::regex("guid=\"([^\"]+)\"")));
    guid = m[1];
    const std::regex var("<ScalarVariable name=\"([^\"]+)\" valueReference=\"([0-9]+)\"");
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), var); it != std::sregex_iterator(); ++it)
      vr[(*it)[1]] = static_cast<fmi2ValueReference>(std::stoul((*it)[2]));
    REQUIRE(vr.size() > 4);
  }
  ~Library() {
    if (handle) dlclose(handle);
  }
};

Library& cardan() {
  static Library lib(GYRO_CARDAN_SO, GYRO_CARDAN_XML);
  return lib;
}
Library& gyrocompass() {
  static Library lib(GYRO_GYROCOMPASS_SO, GYRO_GYROCOMPASS_XML);
  return lib;
}

Library& horizon() {
  static Library lib(GYRO_HORIZON_SO, GYRO_HORIZON_XML);
  return lib;
}

Library& forced() {  // tests/fmu/forced_oscillator.cpp: x'' = -w^2 x + u, u an input
  static Library lib(GYRO_TEST_FORCED_SO, GYRO_TEST_FORCED_XML);
  return lib;
}

/// Everything the instance logged.
struct Log {
  std::vector<std::string> lines;
  bool has(const std::string& s) const {
    for (const auto& l : lines)
      if (l.find(s) != std::string::npos) return true;
    return false;
  }
  std::string all() const {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }
};
void logger(fmi2ComponentEnvironment env, fmi2String, fmi2Status, fmi2String, fmi2String fmt, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  static_cast<Log*>(env)->lines.emplace_back(buf);
}

/// One instance, with helpers that address variables by name.
struct Instance {
  Library& lib;
  std::unique_ptr<Log> log = std::make_unique<Log>();
  fmi2CallbackFunctions cb{logger, nullptr, nullptr, nullptr, nullptr};
  fmi2Component c = nullptr;
  double t = 0;

  explicit Instance(Library& l, const char* name = "test") : lib(l) {
    cb.componentEnvironment = log.get();
    c = lib.fmi2Instantiate(name, fmi2CoSimulation, lib.guid.c_str(), "", &cb, fmi2False, fmi2True);
    REQUIRE(c != nullptr);
  }
  ~Instance() { lib.fmi2FreeInstance(c); }
  fmi2ValueReference ref(const std::string& name) const {
    const auto it = lib.vr.find(name);
    if (it == lib.vr.end()) FAIL("no variable " << name << " in modelDescription.xml");
    return it->second;
  }
  fmi2Status set(const std::string& name, double v) {
    const auto r = ref(name);
    return lib.fmi2SetReal(c, &r, 1, &v);
  }
  fmi2Status set_int(const std::string& name, int v) {
    const auto r = ref(name);
    return lib.fmi2SetInteger(c, &r, 1, &v);
  }
  double get(const std::string& name) {
    const auto r = ref(name);
    double v = NAN;
    REQUIRE(lib.fmi2GetReal(c, &r, 1, &v) == fmi2OK);
    return v;
  }
  std::vector<double> get(const std::vector<std::string>& names) {
    std::vector<double> v;
    for (const auto& n : names) v.push_back(get(n));
    return v;
  }
  /// setup (start 0, stop `stop`), the real parameters, then initialization.
  fmi2Status start(const std::map<std::string, double>& par = {}, double stop = 10) {
    t = 0;
    REQUIRE(lib.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2True, stop) == fmi2OK);
    REQUIRE(lib.fmi2EnterInitializationMode(c) == fmi2OK);
    for (const auto& [name, v] : par) REQUIRE(set(name, v) == fmi2OK);
    return lib.fmi2ExitInitializationMode(c);
  }
  void steps(int n, double h) {
    for (int i = 0; i < n; ++i, t += h) REQUIRE(lib.fmi2DoStep(c, t, h, fmi2True) == fmi2OK);
  }
};

const std::vector<std::string> kCardanOut{"alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"};
const std::vector<std::string> kCompassOut{"x1", "x2", "x3", "x4"};
const std::vector<std::string> kHorizonOut{"tilt_n", "tilt_e", "azimuth_error", "ship_latitude_deg",
                                           "ship_longitude_deg"};

}  // namespace

TEST_CASE("two instances with different parameters evolve independently") {
  const std::map<std::string, double> pa{{"Omega", 1e4}}, pb{{"Omega", 2e3}, {"phi", 0.2}};
  Instance a(cardan(), "a"), b(cardan(), "b");
  a.set_int("push", 2);
  b.set_int("push", 2);
  REQUIRE(a.start(pa) == fmi2OK);
  REQUIRE(b.start(pb) == fmi2OK);
  for (int i = 0; i < 100; ++i) a.steps(1, 0.01), b.steps(1, 0.01);  // interleaved
  Instance alone(cardan(), "alone");
  alone.set_int("push", 2);
  REQUIRE(alone.start(pa) == fmi2OK);
  alone.steps(100, 0.01);
  CHECK(a.get(kCardanOut) == alone.get(kCardanOut));  // bit for bit: b changed nothing of a's
  CHECK(a.get("alpha") != b.get("alpha"));
  // and across the two libraries at once
  Instance g(gyrocompass());
  REQUIRE(g.start({{"mu", 0.2}}, 20) == fmi2OK);
  g.steps(10, 0.5);
  CHECK(std::abs(g.get("x2")) > 0);
}

TEST_CASE("FMU states: get/set and serialize/deserialize continue bit for bit") {
  struct Case {
    Library& lib;
    std::map<std::string, double> par;
    std::vector<std::string> out;
  };
  for (const Case& k : {Case{cardan(), {{"Omega", 3e3}, {"beta0", 0.4}}, kCardanOut},
                        Case{gyrocompass(), {{"mu", 0.25}, {"x1_0", 0.1}}, kCompassOut}}) {
    Instance in(k.lib);
    REQUIRE(in.start(k.par) == fmi2OK);
    in.steps(50, 0.02);
    fmi2FMUstate s = nullptr;
    REQUIRE(k.lib.fmi2GetFMUstate(in.c, &s) == fmi2OK);
    std::size_t size = 0;
    REQUIRE(k.lib.fmi2SerializedFMUstateSize(in.c, s, &size) == fmi2OK);
    std::vector<fmi2Byte> bytes(size);
    REQUIRE(k.lib.fmi2SerializeFMUstate(in.c, s, bytes.data(), size) == fmi2OK);
    const double t_saved = in.t;
    in.steps(50, 0.02);
    const auto uninterrupted = in.get(k.out);

    REQUIRE(k.lib.fmi2SetFMUstate(in.c, s) == fmi2OK);  // back in the same instance
    in.t = t_saved;
    in.steps(50, 0.02);
    CHECK(in.get(k.out) == uninterrupted);

    // into another instance, run with other parameters first: the state brings its own parameters
    Instance other(k.lib, "other");
    REQUIRE(other.start({}) == fmi2OK);
    other.steps(3, 0.1);
    fmi2FMUstate d = nullptr;
    REQUIRE(k.lib.fmi2DeSerializeFMUstate(other.c, bytes.data(), bytes.size(), &d) == fmi2OK);
    REQUIRE(k.lib.fmi2SetFMUstate(other.c, d) == fmi2OK);
    other.t = t_saved;
    other.steps(50, 0.02);
    CHECK(other.get(k.out) == uninterrupted);
    for (auto* p : {&s, &d}) REQUIRE(k.lib.fmi2FreeFMUstate(in.c, p) == fmi2OK);

    // bytes that are not a state of this FMU
    bytes[3] ^= 1;
    fmi2FMUstate bad = nullptr;
    CHECK(k.lib.fmi2DeSerializeFMUstate(other.c, bytes.data(), bytes.size(), &bad) == fmi2Error);
    CHECK(other.log->has("fmi2DeSerializeFMUstate: the bytes are not a serialized state of"));
    CHECK(k.lib.fmi2DeSerializeFMUstate(other.c, bytes.data(), 5, &bad) == fmi2Error);
    CHECK(other.log->has("fmi2DeSerializeFMUstate: 5 bytes are a truncated FMU state"));
  }
}

/// After a failed call: the instance refuses to step, and after fmi2Reset it runs again.
void reset_and_run(Instance& in, const std::vector<std::string>& out) {
  CHECK(in.lib.fmi2DoStep(in.c, in.t, 0.1, fmi2True) == fmi2Error);
  CHECK(in.log->has("fmi2DoStep: not allowed in state error"));
  REQUIRE(in.lib.fmi2Reset(in.c) == fmi2OK);
  REQUIRE(in.start() == fmi2OK);
  INFO(in.log->all());
  in.steps(5, 0.1);
  for (double v : in.get(out)) CHECK(std::isfinite(v));
}

TEST_CASE("an unknown value reference is an error naming it") {
  Instance in(cardan());
  REQUIRE(in.start() == fmi2OK);
  const fmi2ValueReference r = 9999;
  double v = 0;
  CHECK(in.lib.fmi2GetReal(in.c, &r, 1, &v) == fmi2Error);
  INFO(in.log->all());
  CHECK(in.log->has("fmi2GetReal: no Real variable has value reference 9999"));
  reset_and_run(in, kCardanOut);
  // an Integer reference is not a Real one
  const fmi2ValueReference push = in.ref("push");
  CHECK(in.lib.fmi2GetReal(in.c, &push, 1, &v) == fmi2Error);
  CHECK(in.log->has("fmi2GetReal: no Real variable has value reference " + std::to_string(push)));
}

TEST_CASE("a call out of order is an error naming the function and the state") {
  Instance in(cardan());
  CHECK(in.lib.fmi2DoStep(in.c, 0, 0.1, fmi2True) == fmi2Error);
  INFO(in.log->all());
  CHECK(in.log->has("fmi2DoStep: not allowed in state instantiated (allowed in: stepComplete)"));
  reset_and_run(in, kCardanOut);
  // a fixed parameter after initialization
  CHECK(in.set("Omega", 5e3) == fmi2Error);
  CHECK(in.log->has("fmi2SetReal: Omega (value reference " + std::to_string(in.ref("Omega")) +
                    ") is a fixed parameter: set it before fmi2ExitInitializationMode"));
  reset_and_run(in, kCardanOut);
  // an output
  CHECK(in.set("alpha", 1) == fmi2Error);
  CHECK(in.log->has("is an output and cannot be set"));
  reset_and_run(in, kCardanOut);
  // a communication point that is not the FMU's time, a step past the stop time
  CHECK(in.lib.fmi2DoStep(in.c, in.t + 1, 0.1, fmi2True) == fmi2Error);
  CHECK(in.log->has("fmi2DoStep: currentCommunicationPoint 1.5 is not the FMU's time 0.5"));
  reset_and_run(in, kCardanOut);
  CHECK(in.lib.fmi2DoStep(in.c, in.t, 20, fmi2True) == fmi2Error);
  CHECK(in.log->has("fmi2DoStep: the step to t = 20.5 passes the stop time 10 of fmi2SetupExperiment"));
  reset_and_run(in, kCardanOut);
  // fmi2Terminate, then no more steps
  REQUIRE(in.lib.fmi2Terminate(in.c) == fmi2OK);
  CHECK(in.lib.fmi2DoStep(in.c, in.t, 0.1, fmi2True) == fmi2Error);
  CHECK(in.log->has("fmi2DoStep: not allowed in state terminated"));
}

TEST_CASE("a non-physical parameter is an error with gyro's own message") {
  {
    Instance in(cardan());
    CHECK(in.start({{"Omega", 0}}) == fmi2Error);
    INFO(in.log->all());
    CHECK(in.log->has("fmi2ExitInitializationMode: Omega: expected a rotor rate != 0, got 0"));
    reset_and_run(in, kCardanOut);
  }
  {
    Instance in(cardan());
    CHECK(in.start({{"beta0", 1.7}}) == fmi2Error);
    CHECK(in.log->has("fmi2ExitInitializationMode: beta0: expected |beta0| < pi/2, got 1.7"));
    reset_and_run(in, kCardanOut);
  }
  {
    Instance in(cardan());
    CHECK(in.set_int("push", 7) == fmi2Error);
    CHECK(in.log->has("fmi2SetInteger: push: expected compensating (1), released (2) or chi (3), got 7"));
    reset_and_run(in, kCardanOut);
  }
  {
    Instance in(gyrocompass());
    CHECK(in.start({{"g", -1}}) == fmi2Error);
    INFO(in.log->all());
    CHECK(in.log->has("fmi2ExitInitializationMode: g: expected a finite value > 0, got -1"));
    reset_and_run(in, kCompassOut);
  }
  {
    Instance in(gyrocompass());
    CHECK(in.start({{"rtol", 0}}) == fmi2Error);
    CHECK(in.log->has("fmi2ExitInitializationMode: rtol: expected a finite value > 0, got 0"));
    reset_and_run(in, kCompassOut);
  }
}

TEST_CASE("fmi2Instantiate refuses another FMU's GUID and Model Exchange") {
  Log log;
  fmi2CallbackFunctions cb{logger, nullptr, nullptr, nullptr, &log};
  auto& lib = cardan();
  CHECK(lib.fmi2Instantiate("x", fmi2CoSimulation, gyrocompass().guid.c_str(), "", &cb, fmi2False, fmi2False) ==
        nullptr);
  CHECK(log.has("fmi2Instantiate: fmuGUID " + gyrocompass().guid + " is not this FMU's " + lib.guid));
  CHECK(lib.fmi2Instantiate("x", fmi2ModelExchange, lib.guid.c_str(), "", &cb, fmi2False, fmi2False) == nullptr);
  CHECK(log.has("fmi2Instantiate: gyro_cardan is a Co-Simulation FMU only"));
}

TEST_CASE("the Cardan FMU conserves the first integral and starts where the parameters say") {
  Instance in(cardan());
  in.set_int("push", 3);
  REQUIRE(in.start({{"alpha0", 0.1}, {"beta0", -0.3}, {"chi1", 0.5}, {"chi2", -0.25}, {"omega", 2}}) == fmi2OK);
  CHECK(in.get("alpha") == 0.1);
  CHECK(in.get("beta") == -0.3);
  CHECK(in.get("alpha_dot") == 0.5 * 2);  // alpha_dot(0) = omega chi1
  CHECK(in.get("beta_dot") == -0.25 * 2);
  in.steps(100, 0.05);
  // (1.4) is of order 2 omega Omega = 4e4 rad^2/s^2; DOP853 at rtol 1e-10 keeps it to 7e-7 (2e-11 of it) over
  // 5 s; 1e-4 is a hundred times that, and a wrong E0 or a residual of the wrong state is off by O(1e4)
  CHECK(std::abs(in.get("first_integral_residual")) < 1e-4);
}

TEST_CASE("inputs act over exactly the steps they are set for, and FMU states carry them") {
  // x'' = -w^2 x + u with u held over each step: between changes x = u/w^2 + (x_k - u/w^2) cos(w s) + v_k/w sin(w s)
  const double w = 1.3;
  const auto exact = [&](double& x, double& v, double u, double s) {
    const double c = std::cos(w * s), sn = std::sin(w * s), d = x - u / (w * w);
    x = u / (w * w) + d * c + v / w * sn;
    v = -d * w * sn + v * c;
  };
  const std::vector<double> force{0, 1, 1, 1, -2, -2, 0.5, 0.5, 0.5, 0};  // per step of 0.25 s
  Instance in(forced());
  REQUIRE(in.start({{"w", w}, {"x0", 0.3}}) == fmi2OK);
  double x = 0.3, v = 0;
  std::vector<fmi2Byte> bytes;
  std::vector<double> after_save;
  for (std::size_t k = 0; k < force.size(); ++k) {
    if (k == 5) {  // a state after an input change, continued below in another instance
      fmi2FMUstate s = nullptr;
      REQUIRE(forced().fmi2GetFMUstate(in.c, &s) == fmi2OK);
      std::size_t n = 0;
      REQUIRE(forced().fmi2SerializedFMUstateSize(in.c, s, &n) == fmi2OK);
      bytes.resize(n);
      REQUIRE(forced().fmi2SerializeFMUstate(in.c, s, bytes.data(), n) == fmi2OK);
      REQUIRE(forced().fmi2FreeFMUstate(in.c, &s) == fmi2OK);
    }
    REQUIRE(in.set("u", force[k]) == fmi2OK);
    in.steps(1, 0.25);
    exact(x, v, force[k], 0.25);
    // DOP853 at rtol 1e-12 over 2.5 s of an O(1) oscillator: ~1e-12 of error; an input applied one step late
    // or early is off by ~1e-2
    CHECK(std::abs(in.get("x") - x) < 1e-10);
    CHECK(std::abs(in.get("v") - v) < 1e-10);
    if (k >= 5) after_save.push_back(in.get("x"));
  }
  Instance other(forced(), "other");
  fmi2FMUstate d = nullptr;
  REQUIRE(forced().fmi2DeSerializeFMUstate(other.c, bytes.data(), bytes.size(), &d) == fmi2OK);
  REQUIRE(forced().fmi2SetFMUstate(other.c, d) == fmi2OK);
  REQUIRE(forced().fmi2FreeFMUstate(other.c, &d) == fmi2OK);
  other.t = 5 * 0.25;
  for (std::size_t k = 5; k < force.size(); ++k) {
    REQUIRE(other.set("u", force[k]) == fmi2OK);
    other.steps(1, 0.25);
    CHECK(other.get("x") == after_save[k - 5]);  // bit for bit
  }
  // a non-finite input fails the step by name
  REQUIRE(in.set("u", NAN) == fmi2OK);
  CHECK(forced().fmi2DoStep(in.c, in.t, 0.25, fmi2True) == fmi2Error);
  INFO(in.log->all());
  CHECK(in.log->has("fmi2DoStep: u: expected a finite value, got nan"));
  reset_and_run(in, {"x", "v"});
}

// The gyrohorizoncompass FMU: its inputs (speed, course_deg) steer the ship; a change is a ramp over `smoothing`.
TEST_CASE("the horizon FMU: instances are independent, FMU states mid-manoeuvre continue bit for bit") {
  const std::map<std::string, double> pa{{"latitude_deg", 50}, {"tilt0_arcmin", 1}, {"speed", 8}, {"course_deg", 20}},
      pb{{"latitude_deg", -30}, {"delta", 1e-4}, {"speed", 3}};
  const auto manoeuvre = [](Instance& in) {  // 10 min, then a new course and speed, 10 more minutes
    in.steps(10, 60);
    REQUIRE(in.set("course_deg", 110) == fmi2OK);
    REQUIRE(in.set("speed", 12) == fmi2OK);
    in.steps(10, 60);
  };
  Instance a(horizon(), "a"), b(horizon(), "b"), alone(horizon(), "alone");
  REQUIRE(a.start(pa, 86400) == fmi2OK);
  REQUIRE(b.start(pb, 86400) == fmi2OK);
  REQUIRE(alone.start(pa, 86400) == fmi2OK);
  for (int i = 0; i < 10; ++i) a.steps(1, 60), b.steps(1, 60);  // interleaved
  REQUIRE(a.set("course_deg", 110) == fmi2OK);
  REQUIRE(a.set("speed", 12) == fmi2OK);
  a.steps(10, 60);
  manoeuvre(alone);
  CHECK(a.get(kHorizonOut) == alone.get(kHorizonOut));
  CHECK(a.get("ship_latitude_deg") != b.get("ship_latitude_deg"));

  // a state taken during the ramp (the new orders were given at 20 min; smoothing 60 s) continues bit for bit,
  // in this instance and, serialized, in another that has run something else
  Instance in(horizon());
  REQUIRE(in.start(pa, 86400) == fmi2OK);
  manoeuvre(in);
  REQUIRE(in.set("course_deg", 200) == fmi2OK);
  in.steps(1, 30);  // mid-ramp
  fmi2FMUstate s = nullptr;
  REQUIRE(horizon().fmi2GetFMUstate(in.c, &s) == fmi2OK);
  std::size_t size = 0;
  REQUIRE(horizon().fmi2SerializedFMUstateSize(in.c, s, &size) == fmi2OK);
  std::vector<fmi2Byte> bytes(size);
  REQUIRE(horizon().fmi2SerializeFMUstate(in.c, s, bytes.data(), size) == fmi2OK);
  const double t_saved = in.t;
  in.steps(30, 60);
  const auto uninterrupted = in.get(kHorizonOut);
  REQUIRE(horizon().fmi2SetFMUstate(in.c, s) == fmi2OK);
  in.t = t_saved;
  in.steps(30, 60);
  CHECK(in.get(kHorizonOut) == uninterrupted);
  Instance other(horizon(), "other");
  REQUIRE(other.start(pb, 86400) == fmi2OK);
  other.steps(3, 100);
  fmi2FMUstate d = nullptr;
  REQUIRE(horizon().fmi2DeSerializeFMUstate(other.c, bytes.data(), bytes.size(), &d) == fmi2OK);
  REQUIRE(horizon().fmi2SetFMUstate(other.c, d) == fmi2OK);
  other.t = t_saved;
  other.steps(30, 60);
  CHECK(other.get(kHorizonOut) == uninterrupted);
  for (auto* p : {&s, &d}) REQUIRE(horizon().fmi2FreeFMUstate(in.c, p) == fmi2OK);
}

TEST_CASE("the horizon FMU: bad parameters, inputs and calls are errors naming the culprit") {
  {
    Instance in(horizon());
    CHECK(in.start({{"latitude_deg", 95}}) == fmi2Error);
    INFO(in.log->all());
    CHECK(in.log->has("fmi2ExitInitializationMode: latitude_deg: expected |latitude_deg| < 90, got 95"));
    reset_and_run(in, kHorizonOut);
  }
  {
    Instance in(horizon());
    CHECK(in.start({{"delta", 0.5}}) == fmi2Error);
    CHECK(in.log->has("fmi2ExitInitializationMode: delta: expected |delta| < 0.1 rad, got 0.5"));
    reset_and_run(in, kHorizonOut);
  }
  {
    Instance in(horizon());
    CHECK(in.start({{"smoothing", 0}}) == fmi2Error);
    CHECK(in.log->has("smoothing: expected a finite value > 0, got 0"));
    reset_and_run(in, kHorizonOut);
  }
  {
    Instance in(horizon());
    REQUIRE(in.start({{"speed", 5}}, 100) == fmi2OK);
    in.steps(2, 10);
    REQUIRE(in.set("speed", -2) == fmi2OK);  // an input is taken at the next step
    CHECK(in.lib.fmi2DoStep(in.c, in.t, 10, fmi2True) == fmi2Error);
    INFO(in.log->all());
    CHECK(in.log->has("fmi2DoStep: speed: expected a finite value >= 0, got -2"));
    reset_and_run(in, kHorizonOut);
  }
  {
    Instance in(horizon());
    const fmi2ValueReference r = 4242;
    double v = 0;
    REQUIRE(in.start() == fmi2OK);
    CHECK(in.lib.fmi2GetReal(in.c, &r, 1, &v) == fmi2Error);
    CHECK(in.log->has("fmi2GetReal: no Real variable has value reference 4242"));
    reset_and_run(in, kHorizonOut);
    REQUIRE(in.lib.fmi2Terminate(in.c) == fmi2OK);
    CHECK(in.lib.fmi2DoStep(in.c, in.t, 1, fmi2True) == fmi2Error);
    CHECK(in.log->has("fmi2DoStep: not allowed in state terminated"));
  }
}
