// The driver conformance suite (tests/ode/driver_conformance.hpp) over the cvode drivers.
#define GYRO_ALL_DRIVERS CvodeAdams, CvodeAdamsFixedPoint, CvodeBdf
#include "ode/driver_conformance.hpp"
