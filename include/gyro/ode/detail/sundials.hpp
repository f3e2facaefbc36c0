#pragma once
// The C boundary of gyro's SUNDIALS drivers. The solvers' set-up, stepping and error reporting are compiled
// once in src/ behind SundialsSession; a model reaches them as a SundialsModel, a table of function pointers
// over raw double arrays. Only this table and SundialsIntegrator (the resumable integrator of the common
// interface) are instantiated per model type, so this header needs no SUNDIALS header.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#include "gyro/ode/model.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

/// A model as the compiled drivers see it. Each function writes its result; a thrown exception is caught on the
/// compiled side (no exception crosses into C) and rethrown from the driver once SUNDIALS returns.
struct SundialsModel {
  int n = 0;                   ///< state size
  int n_events = 0;            ///< event functions (0: none)
  const void* model = nullptr; ///< the model object
  void (*rhs)(const void* model, double t, const double* x, double* dxdt) = nullptr;
  void (*jacobian)(const void* model, double t, const double* x, double* J) = nullptr;  ///< column-major, optional
  void (*events)(const void* model, double t, const double* x, double* g) = nullptr;    ///< optional
  void (*project)(const void* model, double t, const double* x, double* corr) = nullptr;  ///< corr = P(x) - x, optional
  std::vector<int> directions;  ///< per event: +1 rising, -1 falling, 0 both
};


/// A located root as the compiled drivers report it.
struct SundialsEvent {
  double t = 0;
  std::vector<double> x;
  int index = 0;
  int direction = 0;  ///< +1 rising, -1 falling
};

/// A SUNDIALS solver's memory for one integrator, created once (make_session in src/) and kept across calls:
/// context, vectors, tolerances, linear solver and root functions. Every SUNDIALS flag is checked; a failure is
/// a SolverError naming the call, its flag and the time.
class SundialsSession {
 public:
  virtual ~SundialsSession() = default;
  /// A new run from (t0, x0) (CVodeReInit / ERKStepReInit): statistics and step history start afresh.
  virtual void reset(double t0, const double* x0) = 0;
  /// The state jumps at time() (an input change): CVODE restarts at order 1, ERKStep keeps its step size.
  virtual void restart(const double* x) = 0;
  virtual void set_stop_time(double t) = 0;
  virtual double stop_time() const = 0;  ///< +inf when none is set
  /// One internal step, never past the stop time; roots located in it are appended to `events`.
  virtual void step(std::vector<SundialsEvent>& events) = 0;
  virtual double time() const = 0;           ///< the end of the last step
  virtual double previous_time() const = 0;  ///< its start
  virtual const double* state() const = 0;   ///< at time()
  virtual void dense(double t, double* out) const = 0;  ///< SUNDIALS' interpolant in the last step
  virtual SolveStats stats() const = 0;
  virtual long memory_creations() const = 0;  ///< how often solver memory was created (once per session)
};

template <class M>
SundialsModel sundials_model(const M& model) {
  using State = typename M::State;
  constexpr int N = M::kStateSize;
  SundialsModel s;
  s.n = N;
  s.model = &model;
  s.rhs = [](const void* m, double t, const double* x, double* dxdt) {
    const State xs = Eigen::Map<const State>(x);
    State dx;
    static_cast<const M*>(m)->rhs(t, xs, dx);
    Eigen::Map<State> out(dxdt);
    out = dx;
  };
  if constexpr (HasJacobian<M>)
    s.jacobian = [](const void* m, double t, const double* x, double* J) {
      const State xs = Eigen::Map<const State>(x);
      MatrixOf<M> jac;
      static_cast<const M*>(m)->jacobian(t, xs, jac);
      Eigen::Map<MatrixOf<M>> out(J);  // both column-major
      out = jac;
    };
  if constexpr (HasEvents<M>) {
    s.n_events = M::kEventCount;
    s.events = [](const void* m, double t, const double* x, double* g) {
      const State xs = Eigen::Map<const State>(x);
      EventVectorOf<M> gv;
      static_cast<const M*>(m)->events(t, xs, gv);
      Eigen::Map<EventVectorOf<M>> out(g);
      out = gv;
    };
    for (int i = 0; i < M::kEventCount; ++i) s.directions.push_back(model.event_direction(i));
  }
  if constexpr (HasProjection<M>)
    s.project = [](const void* m, double t, const double* x, double* corr) {
      const State xs = Eigen::Map<const State>(x);
      State p = xs;
      static_cast<const M*>(m)->project(t, p);
      Eigen::Map<State> out(corr);
      out = p - xs;
    };
  return s;
}



/// What a SUNDIALS integrator was told since its last reset, for save/restore. SUNDIALS keeps a run's history
/// (CVODE's Nordsieck array, order and step-size history, ERKStep's controller memory) where its public API can
/// neither read nor write it, so a saved state is the start and the calls since; restoring re-runs them on the
/// same solver memory. SUNDIALS is deterministic, so the continuation is the same bit for bit, counters
/// included; the price is the time of the run since the last reset. The interpolations are calls too: ARKODE's
/// evaluates the right-hand side at the step's end (counted, and kept for the next step).
struct SundialsJournal {
  enum class Op : std::uint8_t { steps, stop_time, restart, inputs, dense };
  struct Entry {
    Op op;
    std::uint64_t count = 0;            ///< steps: how many in a row
    std::vector<double> values;         ///< stop_time, dense: the time; restart: the state
    std::vector<unsigned char> inputs;  ///< inputs: the model's inputs as bytes
  };
  double t0 = 0;
  std::vector<double> x0;
  std::vector<unsigned char> inputs0;  ///< the model's inputs at the reset (none without inputs)
  std::vector<Entry> entries;

  void add_step() {
    if (!entries.empty() && entries.back().op == Op::steps)
      ++entries.back().count;
    else
      entries.push_back({Op::steps, 1, {}, {}});
  }

  std::vector<unsigned char> to_bytes(std::uint32_t n) const {
    std::vector<unsigned char> out;
    const auto put = [&](const void* p, std::size_t k) {
      const auto* c = static_cast<const unsigned char*>(p);
      out.insert(out.end(), c, c + k);
    };
    const auto put_vec = [&](const auto& v) {
      const std::uint64_t k = v.size();
      put(&k, sizeof k);
      put(v.data(), k * sizeof(v[0]));
    };
    put(kMagic, sizeof kMagic);
    put(&n, sizeof n);
    put(&t0, sizeof t0);
    put_vec(x0);
    put_vec(inputs0);
    const std::uint64_t k = entries.size();
    put(&k, sizeof k);
    for (const auto& e : entries) {
      put(&e.op, sizeof e.op);
      put(&e.count, sizeof e.count);
      put_vec(e.values);
      put_vec(e.inputs);
    }
    return out;
  }
  /// @throws InvalidParameter for bytes that to_bytes(n) did not write.
  static SundialsJournal from_bytes(const std::vector<unsigned char>& bytes, std::uint32_t n) {
    std::size_t at = 0;
    const auto get = [&](void* p, std::size_t k) {
      if (k > bytes.size() - at) throw InvalidParameter("saved state", "bytes from save()", "a truncated buffer");
      if (k == 0) return;  // p may be the null data() of an empty vector
      std::memcpy(p, bytes.data() + at, k);
      at += k;
    };
    const auto get_vec = [&](auto& v) {
      std::uint64_t k = 0;
      get(&k, sizeof k);
      if (k > bytes.size()) throw InvalidParameter("saved state", "bytes from save()", "a corrupt length");
      v.resize(static_cast<std::size_t>(k));
      get(v.data(), v.size() * sizeof(v[0]));
    };
    char magic[sizeof kMagic];
    std::uint32_t saved_n = 0;
    get(magic, sizeof magic);
    get(&saved_n, sizeof saved_n);
    if (std::memcmp(magic, kMagic, sizeof magic) != 0 || saved_n != n)
      throw InvalidParameter("saved state", "the state of a SUNDIALS integrator of this model", "other bytes");
    SundialsJournal j;
    get(&j.t0, sizeof j.t0);
    get_vec(j.x0);
    get_vec(j.inputs0);
    std::uint64_t k = 0;
    get(&k, sizeof k);
    if (k > bytes.size()) throw InvalidParameter("saved state", "bytes from save()", "a corrupt length");
    j.entries.resize(static_cast<std::size_t>(k));
    for (auto& e : j.entries) {
      get(&e.op, sizeof e.op);
      if (static_cast<int>(e.op) > static_cast<int>(Op::dense))
        throw InvalidParameter("saved state", "bytes from save()", "an unknown entry");
      get(&e.count, sizeof e.count);
      get_vec(e.values);
      get_vec(e.inputs);
    }
    if (at != bytes.size()) throw InvalidParameter("saved state", "bytes from save()", "trailing bytes");
    if (j.x0.size() != n) throw InvalidParameter("saved state", "bytes from save()", "a start of another size");
    return j;
  }

 private:
  static constexpr char kMagic[8] = {'g', 'y', 'r', 'o', 'S', 'U', 'N', 'D'};
};

/// CVODE or ARKODE (by the options type) as a resumable integrator of the common interface; the solver memory
/// is created once and kept across calls (CvodeIntegrator, ArkodeIntegrator).
template <OdeModel M, class Options>
class SundialsIntegrator {
 public:
  static_assert(std::is_same_v<typename M::Scalar, double>,
                "the SUNDIALS drivers need a double model (SUNDIALS is built in double); use DOP853 for long double");
  using Scalar = double;
  using State = typename M::State;
  static constexpr int N = M::kStateSize;
  using EventType = Event<double, N>;

  /// @throws InvalidParameter for bad options.
  explicit SundialsIntegrator(M model, const Options& opt = {})
      : SundialsIntegrator(std::make_shared<const M>(std::move(model)), opt) {}
  /// Shares `model` (not null) with the caller.
  SundialsIntegrator(std::shared_ptr<const M> model, const Options& opt)
      : model_(require_model(std::move(model))), opt_(opt) {
    opt_.validate(N);
    table_ = std::make_unique<SundialsModel>(sundials_model(*model_));
    session_ = make_session(*table_, opt_);
  }

  /// Starts a run at (t0, x0); the stop time becomes +inf. @throws InvalidParameter for non-finite values.
  void reset(double t0, const State& x0) {
    validate_span(t0, x0, t0);
    session_->reset(t0, x0.data());
    events_.clear();
    sync();
    journal_ = {};
    journal_.t0 = t0;
    journal_.x0.assign(x0.data(), x0.data() + N);
    if constexpr (HasInputs<M>) journal_.inputs0 = input_bytes(model_->inputs());
  }
  /// No step goes past `t` (>= time()).
  void set_stop_time(double t) {
    require_stop_time(t, time());
    session_->set_stop_time(t);
    journal_.entries.push_back({SundialsJournal::Op::stop_time, 0, {t}, {}});
  }
  double stop_time() const { return session_->stop_time(); }
  /// Replaces the state at time() (an input jump).
  void set_state(const State& x) {
    validate_span(time(), x, time());
    session_->restart(x.data());
    events_.clear();
    sync();
    journal_.entries.push_back({SundialsJournal::Op::restart, 0, std::vector<double>(x.data(), x.data() + N), {}});
  }
  /// Models with inputs: replaces the inputs at time() and restarts there (the integrator then holds its own
  /// copy of the model).
  template <HasInputs U = M>
  void set_inputs(const typename U::Inputs& u) {
    apply_inputs(u);
    session_->restart(x_.data());
    events_.clear();
    journal_.entries.push_back({SundialsJournal::Op::inputs, 0, {}, input_bytes(u)});
  }
  /// One internal step, never past the stop time; false, doing nothing, at the stop time.
  bool step() {
    if (time() >= stop_time()) return false;
    raw_.clear();
    session_->step(raw_);
    convert_events();
    sync();
    journal_.add_step();
    return true;
  }

  /// The run as bytes: its start and every call since (SundialsJournal). restore() re-runs them on this
  /// integrator's solver memory, which must have the same model parameters and options: the continuation is
  /// then bit for bit that of the saved run; restoring costs the time of the run since its reset.
  std::vector<unsigned char> save() const { return journal_.to_bytes(N); }
  /// @throws InvalidParameter for bytes that save() of this integrator type did not write.
  void restore(const std::vector<unsigned char>& bytes) {
    SundialsJournal j = SundialsJournal::from_bytes(bytes, N);
    if constexpr (HasInputs<M>) apply_inputs(inputs_from(j.inputs0));
    reset(j.t0, Eigen::Map<const State>(j.x0.data()));
    for (const auto& e : j.entries) switch (e.op) {
        case SundialsJournal::Op::steps:
          for (std::uint64_t i = 0; i < e.count; ++i) {
            raw_.clear();
            session_->step(raw_);
          }
          convert_events();
          sync();
          break;
        case SundialsJournal::Op::stop_time:
          if (e.values.size() != 1) throw InvalidParameter("saved state", "bytes from save()", "a bad stop time");
          session_->set_stop_time(e.values[0]);
          break;
        case SundialsJournal::Op::restart:
          if (e.values.size() != N) throw InvalidParameter("saved state", "bytes from save()", "a bad state");
          session_->restart(e.values.data());
          events_.clear();
          sync();
          break;
        case SundialsJournal::Op::dense: {
          if (e.values.size() != 1) throw InvalidParameter("saved state", "bytes from save()", "a bad time");
          State out;
          session_->dense(e.values[0], out.data());
          break;
        }
        case SundialsJournal::Op::inputs:
          if constexpr (HasInputs<M>) {
            apply_inputs(inputs_from(e.inputs));
            session_->restart(x_.data());
            events_.clear();
          } else {
            throw InvalidParameter("saved state", "bytes from save() of a model without inputs", "inputs");
          }
          break;
      }
    journal_ = std::move(j);
  }
  /// Steps until t lies in the last step (t <= the stop time); x(t) from SUNDIALS' interpolant.
  State advance_to(double t) {
    require_advance_target(t, previous_time(), stop_time());
    while (time() < t) step();
    return dense(t);
  }
  double time() const { return session_->time(); }
  double previous_time() const { return session_->previous_time(); }
  const State& state() const { return x_; }
  State dense(double t) const {
    if (t == time()) return x_;
    require_in_last_step(t, previous_time(), time());
    State out;
    session_->dense(t, out.data());
    journal_.entries.push_back({SundialsJournal::Op::dense, 0, {t}, {}});
    return out;
  }
  const std::vector<EventType>& events() const { return events_; }
  SolveStats stats() const { return session_->stats(); }
  /// How often the solver memory was created: once, whatever the number of calls.
  long memory_creations() const { return session_->memory_creations(); }
  const M& model() const { return *model_; }
  const Options& options() const { return opt_; }

 private:
  void sync() { x_ = Eigen::Map<const State>(session_->state()); }
  void convert_events() {
    events_.clear();
    for (const auto& e : raw_) events_.push_back(EventType{e.t, Eigen::Map<const State>(e.x.data()), e.index, e.direction});
  }
  template <class U>
  static std::vector<unsigned char> input_bytes(const U& u) {
    const auto* c = reinterpret_cast<const unsigned char*>(&u);
    return {c, c + sizeof u};
  }
  template <HasInputs U = M>
  static typename U::Inputs inputs_from(const std::vector<unsigned char>& b) {
    typename U::Inputs u;
    if (b.size() != sizeof u) throw InvalidParameter("saved state", "bytes from save()", "inputs of another size");
    std::memcpy(&u, b.data(), sizeof u);
    return u;
  }
  template <HasInputs U = M>
  void apply_inputs(const typename U::Inputs& u) {
    auto model = std::make_shared<M>(*model_);
    model->set_inputs(u);
    model_ = std::move(model);
    table_->model = model_.get();  // the session calls the model through the table
  }

  std::shared_ptr<const M> model_;
  Options opt_;
  std::unique_ptr<SundialsModel> table_;  // stable address: the session points at it
  std::unique_ptr<SundialsSession> session_;
  State x_;
  std::vector<SundialsEvent> raw_;
  std::vector<EventType> events_;
  mutable SundialsJournal journal_;  // dense() is const, and a call the solver sees
};

/// integrate_cvode and integrate_arkode: the scheduler over a SundialsIntegrator of a model used in place.
template <OdeModel M, class Observer, class Options>
SolveResult<double, M::kStateSize> integrate_sundials(const M& model, double t0, const typename M::State& x0,
                                                      double t_end, Observer& observer, const Options& opt,
                                                      bool exact_outputs) {
  opt.validate(M::kStateSize);
  validate_span(t0, x0, t_end);
  Stopwatch clock;
  // non-owning: the model outlives this call
  SundialsIntegrator<M, Options> in(std::shared_ptr<const M>(std::shared_ptr<const M>(), &model), opt);
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  return run_schedule(in, t0, x0, t_end, observer, opt.output, exact_outputs, clock);
}

}  // namespace gyro::detail
