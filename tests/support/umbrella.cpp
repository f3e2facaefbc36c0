// Compiled, never run: <gyro/gyro.hpp> is self-contained and warning-free under the project's flags.
#include <gyro/gyro.hpp>
