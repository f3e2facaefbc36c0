# The extension module gyro._gyro (nanobind), built by scikit-build-core from pyproject.toml at the repository
# root (`pip install .`). It needs only gyro's headers and Eigen: the bindings integrate with DOP853, so the
# SUNDIALS drivers (src/) are not compiled. Double precision throughout.
cmake_minimum_required(VERSION 3.25)
project(gyro_python LANGUAGES CXX)

if(NOT SKBUILD)
  message(WARNING "python/ is built by `pip install .` from the repository root (scikit-build-core)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanobind CONFIG REQUIRED)

get_filename_component(GYRO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# NOMINSIZE: -O3 as the CLI's Release build, not nanobind's default -Os (the integrations are the hot path;
# neither changes a number: no -ffast-math, no FMA contraction on x86-64's baseline ISA)
nanobind_add_module(_gyro NOMINSIZE
  src/module.cpp src/cardan.cpp src/horizon.cpp src/gyrocompass.cpp src/analysis.cpp)
target_include_directories(_gyro PRIVATE "${GYRO_ROOT}/include" src)
target_link_libraries(_gyro PRIVATE Eigen3::Eigen)
target_compile_options(_gyro PRIVATE -Wall -Wextra)
# every translation unit parses nanobind, its Eigen casters and Eigen: once, as a precompiled header
target_precompile_headers(_gyro PRIVATE <nanobind/nanobind.h> <nanobind/ndarray.h> <nanobind/eigen/dense.h>
                          <nanobind/stl/string.h> <nanobind/stl/optional.h> <Eigen/Dense>)

install(TARGETS _gyro LIBRARY DESTINATION gyro)

# type stubs (nanobind's stubgen) next to the module; a failure leaves the package without them, not broken
option(GYRO_PYTHON_STUBS "Generate gyro/_gyro.pyi with nanobind's stubgen" ON)
if(GYRO_PYTHON_STUBS)
  nanobind_add_stub(_gyro_stub MODULE _gyro OUTPUT _gyro.pyi PYTHON_PATH $<TARGET_FILE_DIR:_gyro>
                    DEPENDS _gyro MARKER_FILE py.typed)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_gyro.pyi ${CMAKE_CURRENT_BINARY_DIR}/py.typed DESTINATION gyro)
endif()
