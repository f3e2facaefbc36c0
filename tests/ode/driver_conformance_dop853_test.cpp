// The driver conformance suite (tests/ode/driver_conformance.hpp) over the dop853 drivers.
#define GYRO_ALL_DRIVERS Dop853
#define GYRO_CONFORMANCE_NAMES  // the check that the suite covers every driver the CLI names
#include "ode/driver_conformance.hpp"
