// gyro._gyro: the extension module of the Python package gyro (pyproject.toml, python/CMakeLists.txt).

#include "common.hpp"
#include "gyro/errors.hpp"

namespace nb = nanobind;

NB_MODULE(_gyro, m) {
  m.doc() = "gyro's C++ library: the models and the subcommands' runs (DOP853, double precision)";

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

  nb::class_<gyro::py::Result>(m, "Result",
                               "A run's output: columns (CSV column name -> numpy float64 array, the numbers the "
                               "CLI writes), summary (the JSON summary's keys and values) and marks (cardan with "
                               "marks=True: the marked points' columns t, alpha, beta, kind, F; else None)")
      .def_ro("columns", &gyro::py::Result::columns)
      .def_ro("summary", &gyro::py::Result::summary)
      .def_ro("marks", &gyro::py::Result::marks)
      .def("__repr__", [](const gyro::py::Result& r) {
        long n = 0;
        std::string cols;
        for (auto [k, v] : r.columns) {
          cols += (cols.empty() ? "" : ", ") + nb::cast<std::string>(k);
          n = long(nb::len(v));
        }
        return "Result(" + std::to_string(n) + " rows: " + cols + ")";
      });

  gyro::py::bind_cardan(m);
  gyro::py::bind_horizon(m);
  gyro::py::bind_gyrocompass(m);
  gyro::py::bind_fluid_top(m);
  gyro::py::bind_analysis(m);
}
