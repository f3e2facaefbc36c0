// gyro._gyro: the extension module of the Python package gyro (pyproject.toml, python/CMakeLists.txt): the CLI's
// subcommands run in-process (command.cpp) and the library's classes.

#include "common.hpp"
#include "gyro/errors.hpp"

namespace nb = nanobind;

NB_MODULE(_gyro, m) {
  m.doc() = "gyro's C++ library: the CLI's subcommands run in-process, and the models' classes (double precision)";

  // gyro::InvalidParameter derives from std::invalid_argument, which nanobind raises as ValueError with what();
  // the translator below makes that explicit. A solver failure is gyro.SolverError (a RuntimeError).
  static nb::exception<gyro::SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  solver_error.attr("__doc__") =
      "A solver failure (a RuntimeError): the message names the call, the flag or reason and the time reached, "
      "e.g. 'integrate_dop853 failed with too many steps (max_steps = 10) at t = ...'";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const gyro::InvalidParameter& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  gyro::py::bind_commands(m);
  gyro::py::bind_cardan(m);
  gyro::py::bind_horizon(m);
  gyro::py::bind_gyrocompass(m);
  gyro::py::bind_fluid_top(m);
  gyro::py::bind_analysis(m);
}
