// Generates the Taylor kernels of the test models (tests/ode/taylor_models.hpp) for tests/ode/taylor_test.cpp.
#include <fstream>
#include <sstream>

#include "gyro/ode/taylor_codegen.hpp"
#include "ode/taylor_models.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  std::ostringstream os;
  gyro::taylor::emit_prologue(os, {"ode/taylor_models.hpp"});
  gyro::taylor::emit_kernel(os, "gyro::test::SeriesProbe", gyro::test::SeriesProbe<double>{});
  gyro::taylor::emit_kernel(os, "gyro::test::Pendulum", gyro::test::Pendulum<double>{});
  gyro::taylor::emit_kernel(os, "gyro::test::Oscillator", gyro::test::Oscillator<double>{});
  gyro::taylor::emit_epilogue(os);
  std::ofstream out(argv[1]);
  out << os.str();
  return out ? 0 : 1;
}
