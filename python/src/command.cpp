// The CLI's own subcommands, run in-process: gyro.cardan(...), gyro.horizon(...), gyro.sweep(...) and the others
// (gyro/_commands.py) turn their keyword arguments into the subcommand's argument vector and run it here through
// the set-up, parse and checks of `gyro` itself (apps/cli/command.hpp setup_subcommand, cli/config.hpp,
// cli/prepare_run.hpp) under a capturing run context that keeps every record (apps/cli/run_context.hpp): the
// doubles the command passed to its CSV writer, so the arrays equal the CLI's CSV by construction, and the
// summary's items with their machine keys and typed values. One command, two front ends: no option, default,
// check, driver or column is repeated here.
//
// The run goes on a thread of its own, the GIL released; the calling thread waits for it, and every 50 ms takes
// the GIL to run Python's signal handlers (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt there). A raised
// exception sets the stop of this run's context only (another thread's run goes on), the run stops at its next
// poll (every right-hand side or step) and the exception is raised once it has.

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.hpp"
#include "cli/config.hpp"
#include "cli/output.hpp"
#include "cli/prepare_run.hpp"
#include "cli/run_context.hpp"
#include "cli/run_control.hpp"
#include "common.hpp"
#include "gyro/errors.hpp"

namespace gyro::py {
namespace {

namespace cli = gyro::cli;

[[noreturn]] void keyboard_interrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw nb::python_error();
}

const cli::Command& find_command(const std::string& name) {
  for (const auto& c : cli::commands())
    if (c.name == name) return c;
  throw nb::value_error(("no subcommand '" + name + "'").c_str());
}

/// A CSV captured row-major: name -> 1-D float64 array (owning its data), in the CSV's column order.
nb::dict columns_of(const cli::CapturedOutput& out) {
  nb::dict d;
  const std::size_t text = out.text_columns, numbers = out.columns.size() - text;
  const std::size_t rows = numbers ? out.values.size() / numbers : text ? out.fields.size() / text : 0;
  for (std::size_t c = 0; c < numbers; ++c) {
    std::vector<double> v(rows);
    for (std::size_t r = 0; r < rows; ++r) v[r] = out.values[r * numbers + c];
    d[out.columns[c].c_str()] = array_of(std::move(v));
  }
  // text columns (a grid point's status and message) as lists of str: the package makes them object arrays
  for (std::size_t c = 0; c < text; ++c) {
    nb::list v;
    for (std::size_t r = 0; r < rows; ++r) v.append(nb::str(out.fields[r * text + c].c_str()));
    d[out.columns[numbers + c].c_str()] = v;
  }
  return d;
}

/// What a run left: its exit status, or what it threw, and an I/O error met in a destructor.
struct Outcome {
  int code = 0;
  std::exception_ptr error;
  std::string io_error;
};

/// Sets up `command` as main does, parses `args` (the options after the subcommand's name), checks them and runs
/// it, on this thread, under `context`.
Outcome run_captured(const cli::Command& command, std::vector<std::string> args, cli::RunContext& context) {
  Outcome out;
  cli::CapturedRun captured(context);
  cli::pending_io_error().clear();
  try {
    CLI::App app{command.description, command.name};
    const cli::RunFn run = cli::setup_subcommand(command, app);
    args = cli::expand_config(std::move(args), app);
    std::reverse(args.begin(), args.end());  // CLI11 parses a reversed vector
    app.parse(args);
    cli::prepare_run(app);
    out.code = run();
  } catch (...) {
    out.error = std::current_exception();
  }
  out.io_error = cli::pending_io_error();
  return out;
}

/// _run(command, args): (outputs, summary). outputs: each output's path as given -> its columns (a CSV) or its
/// text; summary: machine key -> float, int or str. An exit status other than 0 raises (130: KeyboardInterrupt).
nb::tuple run_command(const std::string& name, std::vector<std::string> args) {
  const cli::Command& command = find_command(name);
  cli::RunContext context;
  context.keep_records = true;
  Outcome out;
  std::optional<nb::python_error> raised;  // by a signal handler during the run
  {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    nb::gil_scoped_release release;
    std::thread worker([&] {
      Outcome o = run_captured(command, std::move(args), context);
      std::lock_guard lock(m);
      out = std::move(o);
      done = true;
      cv.notify_one();
    });
    std::unique_lock lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (raised) continue;
      lock.unlock();
      {
        nb::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          raised.emplace();  // takes the exception out of the interpreter until the run has stopped
          context.stop = true;
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (raised) throw std::move(*raised);
  if (out.error) {
    try {
      std::rethrow_exception(out.error);
    } catch (const cli::Interrupted&) {
      keyboard_interrupt();
    }
  }
  if (!out.io_error.empty()) throw std::runtime_error("I/O error: " + out.io_error);
  if (out.code == cli::kExitInterrupted) keyboard_interrupt();
  if (out.code != cli::kExitOk)
    throw std::runtime_error("gyro " + name + " ended with exit status " + std::to_string(out.code));
  nb::dict outputs;
  for (const auto& [path, o] : context.outputs) {
    if (!o.columns.empty())
      outputs[path.c_str()] = columns_of(o);
    else
      outputs[path.c_str()] = nb::str(o.text.data(), o.text.size());
  }
  nb::dict summary;
  for (const auto& [k, v] : context.summary_values)
    std::visit([&, &k = k](const auto& x) { summary[k.c_str()] = nb::cast(x); }, v);
  return nb::make_tuple(outputs, summary);
}

/// _options(command): each long option of the subcommand as (name, flag, default, type, description), name
/// without the dashes; default "" where it has none.
std::vector<nb::tuple> command_options(const std::string& name) {
  const cli::Command& command = find_command(name);
  CLI::App app{command.description, command.name};
  (void)cli::setup_subcommand(command, app);
  std::vector<nb::tuple> out;
  for (const CLI::Option* o : app.get_options()) {
    const std::string long_name = o->get_name();
    if (long_name.rfind("--", 0) != 0 || long_name == "--help") continue;
    out.push_back(nb::make_tuple(long_name.substr(2), o->get_expected_min() == 0, o->get_default_str(),
                                 o->get_type_name(), o->get_description()));
  }
  return out;
}

}  // namespace

void bind_commands(nb::module_& m) {
  using namespace nb::literals;
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const CLI::ParseError& e) {  // a value CLI11 cannot read, an option it does not know
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const cli::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  m.def("_run", &run_command, "command"_a, "args"_a,
        "Runs the subcommand `command` with the arguments `args` (after its name) as `gyro` does, capturing its "
        "outputs: (outputs, summary). gyro.cardan(...) and the others call it.");
  m.def("_options", &command_options, "command"_a,
        "The long options of a subcommand: (name, flag, default, type, description) each.");
  m.def("_commands", [] {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& c : cli::commands()) v.emplace_back(c.name, c.description);
    return v;
  }, "The subcommands: (name, description) each.");
}

}  // namespace gyro::py
