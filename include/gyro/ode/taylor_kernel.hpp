#pragma once
/// @file
/// The compiled Taylor-coefficient kernel of a model: `TaylorKernel<M>` is specialised by a header generated at
/// build time (taylor_codegen.hpp; gyro's own models: `gyro/generated/taylor_kernels.hpp`, CMake target
/// gyro::taylor). A model without one cannot use the Taylor driver.

#include <concepts>
#include <cstdint>

namespace gyro {

/// Specialised by the generated headers; the primary template is never defined.
template <class M>
struct TaylorKernel;

/// A model whose Taylor kernel has been generated (and included).
template <class M>
concept HasTaylorKernel = requires {
  { TaylorKernel<M>::kSignature } -> std::convertible_to<std::uint64_t>;
  TaylorKernel<M>::kRows;
};

}  // namespace gyro
