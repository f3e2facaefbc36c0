// The driver conformance suite (tests/ode/driver_conformance.hpp) over the arkode drivers.
#define GYRO_ALL_DRIVERS ArkodeFehlberg78, ArkodeVerner65, ArkodeDp745
#include "ode/driver_conformance.hpp"
