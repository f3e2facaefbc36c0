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

# the module and its stubs (python/module.cmake: the same description as the Release build's, GYRO_BUILD_PYTHON)
set(GYRO_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR})
include(${CMAKE_CURRENT_SOURCE_DIR}/module.cmake)
