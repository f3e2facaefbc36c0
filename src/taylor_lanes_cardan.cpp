// The Cardan gyro's Taylor kernel on SIMD lanes (gyro/ode/taylor_lanes.hpp), compiled once for AVX2 + FMA
// (4 lanes) and for AVX-512 (8 lanes) in this otherwise x86-64-baseline TU; the ensemble drivers pick the widest
// that the processor runs. The sanitizer build compiles none (width 0: the drivers use the header's loop kernel,
// whose rows the sanitizers check at a fraction of the compile time).
#include "gyro/generated/taylor_kernels.hpp"

namespace gyro {

using CardanLanes = TaylorLaneKernel<CardanGyro<double>>;

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
int CardanLanes::width() { return detail::taylor::processor_lanes(); }
void CardanLanes::series(const Lanes<4>* c, Lanes<4> (*w)[detail::taylor::kLaneStride], int p) {
  detail::taylor::lane_series<TaylorKernel<CardanGyro<double>>, 4>(c, w, p);
}
void CardanLanes::series(const Lanes<8>* c, Lanes<8> (*w)[detail::taylor::kLaneStride], int p) {
  detail::taylor::lane_series<TaylorKernel<CardanGyro<double>>, 8>(c, w, p);
}
#else
int CardanLanes::width() { return 0; }
void CardanLanes::series(const Lanes<4>*, Lanes<4> (*)[detail::taylor::kLaneStride], int) {}
void CardanLanes::series(const Lanes<8>*, Lanes<8> (*)[detail::taylor::kLaneStride], int) {}
#endif

}  // namespace gyro
