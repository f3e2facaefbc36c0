// The Cardan gyro's Taylor kernel on SIMD lanes (gyro/ode/taylor_lanes.hpp), compiled once for AVX2 + FMA
// (4 lanes) and for AVX-512 (8 lanes) in this otherwise x86-64-baseline TU; the ensemble drivers pick the widest
// that the processor runs. The sanitizer build compiles none (width 0: the drivers use the header's loop kernel,
// whose rows the sanitizers check at a fraction of the compile time).
#include "gyro/generated/taylor_kernels.hpp"

#if defined(__x86_64__) && !defined(GYRO_LANES_SANITIZED) && defined(__GLIBC__)
#include <immintrin.h>

// glibc's vector math (libmvec, the x86-64 vector function ABI): sin, cos, log and exp of 4 or 8 lanes in one
// call, where the lanes' own call libm once per lane (per trajectory and step: 4 sin/cos at order 0, a fifth of
// the kernel's time on 8 lanes, and 2 log + 1 exp for the step size, a tenth of the step). libmvec's results are
// within 4 ulp, not libm's: the ensemble then differs from the scalar driver by rounding, as its reassociated
// sums and FMAs already do.
extern "C" {
__m256d _ZGVdN4v_sin(__m256d);
__m256d _ZGVdN4v_cos(__m256d);
__m256d _ZGVdN4v_log(__m256d);
__m256d _ZGVdN4v_exp(__m256d);
__m512d _ZGVeN8v_sin(__m512d);
__m512d _ZGVeN8v_cos(__m512d);
__m512d _ZGVeN8v_log(__m512d);
__m512d _ZGVeN8v_exp(__m512d);
}

namespace {
/// Lanes<L> with libmvec's sin and cos (found by argument-dependent lookup before the base's); only this TU
/// instantiates the kernels with it.
template <int L>
struct VectorMathLanes : gyro::Lanes<L> {
  using Base = gyro::Lanes<L>;
  using Base::Base;
  VectorMathLanes() = default;
  [[gnu::always_inline]] VectorMathLanes(const Base& b) : Base(b) {}  // NOLINT: the kernels' arithmetic
};
// (inlined by the flattened kernels into their AVX2 and AVX-512 code, where the vector ABI holds)
#define GYRO_VECTOR_MATH(f, L, name) \
  inline VectorMathLanes<L> f(const VectorMathLanes<L>& a) { return gyro::Lanes<L>(name(a.v)); }
GYRO_VECTOR_MATH(sin, 4, _ZGVdN4v_sin)
GYRO_VECTOR_MATH(cos, 4, _ZGVdN4v_cos)
GYRO_VECTOR_MATH(log, 4, _ZGVdN4v_log)
GYRO_VECTOR_MATH(exp, 4, _ZGVdN4v_exp)
GYRO_VECTOR_MATH(sin, 8, _ZGVeN8v_sin)
GYRO_VECTOR_MATH(cos, 8, _ZGVeN8v_cos)
GYRO_VECTOR_MATH(log, 8, _ZGVeN8v_log)
GYRO_VECTOR_MATH(exp, 8, _ZGVeN8v_exp)
#undef GYRO_VECTOR_MATH
}  // namespace
#define GYRO_LANES(L) VectorMathLanes<L>
#else
#define GYRO_LANES(L) gyro::Lanes<L>
#endif

namespace gyro {

using CardanLanes = TaylorLaneKernel<CardanGyro<double>>;

#if defined(__x86_64__) && !defined(GYRO_LANES_SANITIZED)
int CardanLanes::width() { return detail::taylor::processor_lanes(); }
void CardanLanes::series(const Lanes<4>* c, Lanes<4> (*w)[detail::taylor::kLaneStride], int p) {
  detail::taylor::lane_series<TaylorKernel<CardanGyro<double>>, 4, GYRO_LANES(4)>(c, w, p);
}
void CardanLanes::series(const Lanes<8>* c, Lanes<8> (*w)[detail::taylor::kLaneStride], int p) {
  detail::taylor::lane_series<TaylorKernel<CardanGyro<double>>, 8, GYRO_LANES(8)>(c, w, p);
}
void CardanLanes::step(LaneStep<4, 4>& s, const Lanes<4> (*w)[detail::taylor::kLaneStride]) {
  detail::taylor::lane_step_avx2<4, GYRO_LANES(4)>(s, w);
}
void CardanLanes::step(LaneStep<8, 4>& s, const Lanes<8> (*w)[detail::taylor::kLaneStride]) {
  detail::taylor::lane_step_avx512<4, GYRO_LANES(8)>(s, w);
}
#else
int CardanLanes::width() { return 0; }
void CardanLanes::series(const Lanes<4>*, Lanes<4> (*)[detail::taylor::kLaneStride], int) {}
void CardanLanes::series(const Lanes<8>*, Lanes<8> (*)[detail::taylor::kLaneStride], int) {}
void CardanLanes::step(LaneStep<4, 4>&, const Lanes<4> (*)[detail::taylor::kLaneStride]) {}
void CardanLanes::step(LaneStep<8, 4>&, const Lanes<8> (*)[detail::taylor::kLaneStride]) {}
#endif

}  // namespace gyro
