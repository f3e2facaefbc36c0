#pragma once
/// @file
/// Umbrella header: everything gyro provides.

#include "gyro/errors.hpp"
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/driver.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/version.hpp"
