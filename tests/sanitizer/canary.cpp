// Deliberate faults, built only in the sanitizer build (GYRO_SANITIZE), so that a sanitizer pass that
// silently stopped instrumenting (a lost flag, a wrong build type) fails instead of passing vacuously.
//   canary heap-overflow   reads one element past a heap array of the size gyro's drivers allocate
//   canary signed-overflow overflows an int, as an unchecked step counter would
// Each must be reported by AddressSanitizer / UndefinedBehaviorSanitizer; exit 0 means the sanitizer is off.
#include <climits>
#include <cstdio>
#include <cstring>
#include <memory>

namespace {
volatile int sink;
}

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  if (std::strcmp(argv[1], "heap-overflow") == 0) {
    auto x = std::make_unique<double[]>(4);
    volatile int i = 4;  // volatile: the compiler cannot prove the read out of bounds and drop it
    sink = static_cast<int>(x[static_cast<std::size_t>(i)]);
  } else if (std::strcmp(argv[1], "signed-overflow") == 0) {
    volatile int n = INT_MAX;
    sink = n + 1;
  } else {
    return 2;
  }
  std::puts("canary: no sanitizer report");
  return 0;
}
