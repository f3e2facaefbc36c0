# The extension module gyro._gyro (nanobind), built by scikit-build-core from pyproject.toml at the repository
# root (`pip install .`). It links the CLI's own subcommands (apps/: their options, checks, drivers - DOP853, Taylor,
# CVODE, ARKODE - and columns), which the package runs in-process (src/command.cpp), with the library's classes
# bound beside them. Double precision throughout.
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
find_package(nanobind CONFIG REQUIRED)

get_filename_component(GYRO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
# the project itself, for its targets only (the CLI's objects, the SUNDIALS drivers, the Taylor kernels): no tests,
# no executable built, no MPI (the sweep's threads back end), position-independent for the shared module; its
# install rules are not the wheel's (pyproject.toml installs the component python only)
set(GYRO_BUILD_APPS ON)
set(GYRO_BUILD_TESTS OFF)
set(GYRO_BUILD_BENCH OFF)
set(GYRO_BUILD_FMUS OFF)
set(GYRO_BUILD_PYTHON OFF)
set(GYRO_WITH_MPI OFF CACHE STRING "" FORCE)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_subdirectory(${GYRO_ROOT} gyro EXCLUDE_FROM_ALL)

# NOMINSIZE: -O3 as the CLI's Release build, not nanobind's default -Os (the integrations are the hot path;
# neither changes a number: no -ffast-math, no FMA contraction on x86-64's baseline ISA)
nanobind_add_module(_gyro NOMINSIZE
  src/module.cpp src/command.cpp src/cardan.cpp src/horizon.cpp src/gyrocompass.cpp src/analysis.cpp)
target_include_directories(_gyro PRIVATE src)
# the object library's objects (with their registrations of the subcommands) go into the module
target_link_libraries(_gyro PRIVATE gyro_cli_objects)
target_compile_options(_gyro PRIVATE -Wall -Wextra)
# every translation unit parses nanobind, its Eigen casters and Eigen: once, as a precompiled header
target_precompile_headers(_gyro PRIVATE <nanobind/nanobind.h> <nanobind/ndarray.h> <nanobind/eigen/dense.h>
                          <nanobind/stl/string.h> <nanobind/stl/optional.h> <Eigen/Dense>)

install(TARGETS _gyro LIBRARY DESTINATION gyro COMPONENT python)

# type stubs (nanobind's stubgen) next to the module; a failure leaves the package without them, not broken
option(GYRO_PYTHON_STUBS "Generate gyro/_gyro.pyi with nanobind's stubgen" ON)
if(GYRO_PYTHON_STUBS)
  nanobind_add_stub(_gyro_stub MODULE _gyro OUTPUT _gyro.pyi PYTHON_PATH $<TARGET_FILE_DIR:_gyro>
                    DEPENDS _gyro MARKER_FILE py.typed)
  # the subcommands' functions (gyro/_commands.py), whose signatures are made from the CLI's options at import:
  # their stub from the module imported beside the built extension
  nanobind_add_stub(_commands_stub MODULE _commands OUTPUT _commands.pyi
                    PYTHON_PATH $<TARGET_FILE_DIR:_gyro> ${CMAKE_CURRENT_SOURCE_DIR}/gyro DEPENDS _gyro _gyro_stub)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_gyro.pyi ${CMAKE_CURRENT_BINARY_DIR}/_commands.pyi
                ${CMAKE_CURRENT_BINARY_DIR}/py.typed DESTINATION gyro COMPONENT python)
endif()
