cmake_minimum_required(VERSION 3.25)
project(gyro VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simulation and analysis of classical gyroscopic instruments")

set(GYRO_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(GYRO_BUILD_TESTS "Build the test suite" ${GYRO_TOP_LEVEL})
option(GYRO_BUILD_APPS "Build the gyro command-line tool" ${GYRO_TOP_LEVEL})
option(GYRO_BUILD_BENCH "Build the benchmarks (ctest -L bench)" ${GYRO_TOP_LEVEL})
option(GYRO_WERROR "Treat warnings as errors" OFF)
option(GYRO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GYRO_BUILD_FMUS "Build the FMI 2.0 Co-Simulation FMUs (target fmus; needs scripts/setup.sh's .venv)" OFF)
if(GYRO_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(GYRO_FUZZ_DEFAULT ON)
else()
  set(GYRO_FUZZ_DEFAULT OFF)
endif()
option(GYRO_FUZZ "Build the libFuzzer targets (tests/fuzz; clang with GYRO_SANITIZE)" ${GYRO_FUZZ_DEFAULT})
option(GYRO_BUILD_PYTHON "Build the Python package into <build>/python and test it (pytest; and pip install . with a subset; needs .venv)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint)

# --- compile flags for gyro's own targets (not propagated to consumers) ---
add_library(gyro_warnings INTERFACE)
target_compile_options(gyro_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${GYRO_WERROR}>:-Werror>)
if(GYRO_SANITIZE)
  # -O1 with line tables only: the sanitizers' checks and stack traces at a fifth of -O2 -g's compile time
  # (the flattened DOP853 stages and Eigen's expression templates dominate it). Eigen's assertions stay on.
  target_compile_options(gyro_warnings INTERFACE -O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(gyro_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(GYRO_FUZZ AND NOT (GYRO_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  message(FATAL_ERROR "GYRO_FUZZ needs clang (libFuzzer) and GYRO_SANITIZE=ON; the sanitize preset has both")
endif()

# --- gyro::core: the header library on Eigen alone (models, DOP853, analyses) ---
add_library(gyro_core INTERFACE)
add_library(gyro::core ALIAS gyro_core)
set_target_properties(gyro_core PROPERTIES EXPORT_NAME core)
target_compile_features(gyro_core INTERFACE cxx_std_20)
target_include_directories(gyro_core INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                               $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gyro_core INTERFACE Eigen3::Eigen)

# --- the compiled part: the CVODE and ARKODE drivers' bodies, once for every model ---
# SUNDIALS is private: gyro's headers do not include it, so a consumer needs its libraries, not its headers.
add_library(gyro_sundials STATIC src/sundials_support.cpp src/cvode.cpp src/arkode.cpp)
add_library(gyro::sundials ALIAS gyro_sundials)
set_target_properties(gyro_sundials PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sundials)
target_link_libraries(gyro_sundials PUBLIC gyro_core
                                    PRIVATE SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
                                            SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
                                            SUNDIALS::sunnonlinsolfixedpoint_shared $<BUILD_INTERFACE:gyro_warnings>)

# --- gyro::gyro: core + the SUNDIALS drivers + threads (the CLI's parallel grids) ---
find_package(Threads REQUIRED)
add_library(gyro INTERFACE)
add_library(gyro::gyro ALIAS gyro)
target_link_libraries(gyro INTERFACE gyro_core gyro_sundials Threads::Threads)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/gyro/version.hpp @ONLY)

# --- install and export ---
install(DIRECTORY include/gyro DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/gyro/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyro)
# two export sets, so a consumer of gyro::core alone never loads the SUNDIALS-dependent targets
install(TARGETS gyro_core EXPORT gyroCoreTargets INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS gyro gyro_sundials EXPORT gyroTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(GYRO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gyro)
install(EXPORT gyroCoreTargets NAMESPACE gyro:: DESTINATION ${GYRO_CMAKE_DIR})
install(EXPORT gyroTargets NAMESPACE gyro:: DESTINATION ${GYRO_CMAKE_DIR})
configure_package_config_file(cmake/gyroConfig.cmake.in ${PROJECT_BINARY_DIR}/gyroConfig.cmake
                              INSTALL_DESTINATION ${GYRO_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gyroConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gyroConfig.cmake ${PROJECT_BINARY_DIR}/gyroConfigVersion.cmake
        DESTINATION ${GYRO_CMAKE_DIR})

# the build-time generators (the Taylor kernels of gyro's models: target gyro::taylor)
add_subdirectory(tools)
if(GYRO_BUILD_APPS)
  add_subdirectory(apps)
endif()
# the Python module right after the CLI it links (Ninja starts the jobs in the order the targets are defined: its
# translation units then compile beside the tests', not alone at the end)
if(GYRO_BUILD_PYTHON)
  enable_testing()
  add_subdirectory(python/tests)
endif()
if(GYRO_BUILD_FMUS)
  add_subdirectory(fmu)
endif()
if(GYRO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GYRO_BUILD_BENCH)
  enable_testing()
  add_subdirectory(bench)
endif()
