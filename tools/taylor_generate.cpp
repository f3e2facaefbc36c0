// The Taylor kernel generator of gyro's models (include/gyro/ode/taylor_codegen.hpp): records each model's
// right-hand side once and writes the header of its compiled Taylor-coefficient kernels.
//   gyro_taylor_generate OUTPUT.hpp
#include <cstdio>
#include <fstream>
#include <sstream>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/analysis/resonance.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/taylor_codegen.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.hpp\n", argv[0]);
    return 2;
  }
  std::ostringstream os;
  gyro::taylor::emit_prologue(os, {"gyro/models/cardan_gyro.hpp", "gyro/analysis/marked_points.hpp",
                                   "gyro/analysis/resonance.hpp"});
  // the structure does not depend on the parameter values: the defaults serve every parameter set
  const gyro::CardanGyro<double> cardan{gyro::CardanParameters{}};
  gyro::taylor::emit_kernel(os, "gyro::CardanGyro", cardan);
  // with the marked-point event dF/dt (the marked points, the averaging driver's micro-integrations)
  gyro::taylor::emit_kernel(os, "gyro::CardanMarks", gyro::CardanMarks<double>(cardan));
  // the gyrocompass's fundamental-matrix ODE (its Floquet monodromy on the Taylor driver)
  gyro::taylor::emit_kernel(os, "gyro::GyrocompassFundamentalOde",
                            gyro::GyrocompassFundamentalOde<double>(gyro::Gyrocompass<double>({})));
  // the ensemble drivers' lane kernels, compiled by src/taylor_lanes_cardan.cpp (gyro::taylor_lanes)
  gyro::taylor::emit_lane_kernel_declaration(os, "gyro::CardanGyro<double>");
  gyro::taylor::emit_epilogue(os);
  std::ofstream out(argv[1]);
  out << os.str();
  return out ? 0 : 1;
}
