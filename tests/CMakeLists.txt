find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main compiled once. Every tests/<area>/<name>_test.cpp is its own executable
# test_<name> (so one area builds and runs without the others), registered with ctest case by case.
# [.slow] cases are hidden from the default run; `ctest -L slow` runs them.
#
# The sanitizer build (GYRO_SANITIZE) builds only what exercises memory and the C boundary: the ODE drivers
# (tests/ode: DOP853's buffers, SUNDIALS' vectors, matrices and callbacks), the CLI with its readers and
# writers (tests/cli: its unit tests and its command-line tests), and the canaries that show the sanitizers are live (tests/sanitizer). The numerical
# analyses run in the Release pass only: under ASan they cost minutes of compile time each and exercise no
# memory the drivers' tests do not.
add_library(gyro_catch_main OBJECT catch_main.cpp)
target_link_libraries(gyro_catch_main PUBLIC Catch2::Catch2)
# the tests' standard, so Catch2 sees the same library features (std::string_view's StringMaker) on both sides
target_compile_features(gyro_catch_main PUBLIC cxx_std_20)
# the runner (command line, reporters, matchers' bodies) is never timed: unoptimised, where -O3 costs 70 s of
# compile time (the Release build's largest object)
target_compile_options(gyro_catch_main PRIVATE -O0)
# One precompiled header for every test executable: catch.hpp (Catch2 v2's single header, 17 000 lines), Eigen and
# the standard headers the tests use, parsed once instead of once a test. REUSE_FROM needs the same flags in
# every test (the same libraries below); an include folder more (test_earth, test_taylor) does not matter to it.
# Its own object library, so that the tests wait for the header only, not for another test's link.
add_library(gyro_test_pch OBJECT support/pch.cpp)
target_link_libraries(gyro_test_pch PRIVATE gyro::gyro Catch2::Catch2 gyro_warnings)
target_compile_features(gyro_test_pch PRIVATE cxx_std_20)
target_precompile_headers(gyro_test_pch PRIVATE <catch2/catch.hpp> <Eigen/Dense> <algorithm> <array> <cmath>
                          <limits> <numbers> <span> <sstream> <string> <string_view> <vector>)
add_custom_target(gyro_tests)
# The umbrella header compiles on its own (nothing else includes all of it).
if(NOT GYRO_SANITIZE)
  add_library(gyro_umbrella_check OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/umbrella.cpp)
  target_link_libraries(gyro_umbrella_check PRIVATE gyro::gyro gyro_warnings)
  add_dependencies(gyro_tests gyro_umbrella_check)
endif()

if(GYRO_SANITIZE)
  set(GYRO_TEST_LABELS sanitize)  # one label: catch_discover_tests cannot pass a list
  file(GLOB GYRO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ode/*_test.cpp
                                               ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
  # the ensemble drivers' lanes are fixed-size arithmetic (test_taylor's ensemble case runs them under the
  # sanitizers); their own tests cost 100 s of CPU time to compile under clang's ASan
  list(FILTER GYRO_TEST_SOURCES EXCLUDE REGEX "taylor_ensemble_test")
else()
  set(GYRO_TEST_LABELS unit)
  file(GLOB_RECURSE GYRO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
endif()
# Ninja starts jobs in the order the targets are defined: the slowest translation units (the conformance
# suites) first, so that no core idles at the end of a two-core build while one of them compiles alone.
set(GYRO_SLOW_FIRST ${GYRO_TEST_SOURCES})
list(FILTER GYRO_SLOW_FIRST INCLUDE REGEX "conformance")
list(FILTER GYRO_TEST_SOURCES EXCLUDE REGEX "conformance")
list(SORT GYRO_SLOW_FIRST ORDER DESCENDING)  # dop853 (the slowest) first
set(GYRO_TEST_SOURCES ${GYRO_SLOW_FIRST} ${GYRO_TEST_SOURCES})
foreach(src IN LISTS GYRO_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" name ${name})
  set(exe test_${name})
  add_executable(${exe} ${src} $<TARGET_OBJECTS:gyro_catch_main>)
  target_link_libraries(${exe} PRIVATE gyro::gyro Catch2::Catch2 gyro_warnings)
  target_precompile_headers(${exe} REUSE_FROM gyro_test_pch)
  # tests/ for the shared test support; apps/ for the CLI's run-time driver choice (tests/ode/driver_test.cpp)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/apps)
  add_dependencies(gyro_tests ${exe})
  catch_discover_tests(${exe} TEST_SPEC "~[.]" TEST_PREFIX "${name}: " PROPERTIES LABELS "${GYRO_TEST_LABELS}")
  add_test(NAME "${name}: slow cases" COMMAND ${exe} "[.slow]")
  set_tests_properties("${name}: slow cases" PROPERTIES LABELS slow SKIP_RETURN_CODE 4)
endforeach()

# GeographicLib (Debian libgeographiclib-dev, scripts/setup.sh) is the independent reference of the WGS-84 radii,
# normal gravity and rhumb lines (tests/models/earth_test.cpp); the library itself does not use it.
if(TARGET test_earth)
  find_library(GYRO_GEOGRAPHICLIB GeographicLib REQUIRED)
  find_path(GYRO_GEOGRAPHICLIB_INCLUDE GeographicLib/NormalGravity.hpp REQUIRED)
  target_link_libraries(test_earth PRIVATE ${GYRO_GEOGRAPHICLIB})
  target_include_directories(test_earth SYSTEM PRIVATE ${GYRO_GEOGRAPHICLIB_INCLUDE})
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/ode/taylor_kernels.cmake)
# the averaging driver on Taylor micro-integrations (the marked-point model's generated kernel)
if(TARGET test_marked_point_averaging)
  target_link_libraries(test_marked_point_averaging PRIVATE gyro_taylor)
endif()
# the Floquet monodromy on the Taylor driver (the gyrocompass's fundamental-matrix ODE's generated kernel)
if(TARGET test_floquet)
  target_link_libraries(test_floquet PRIVATE gyro_taylor)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fmu/fmu_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/nmea/nmea_tests.cmake)
if(NOT GYRO_SANITIZE)
  include(${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_tests.cmake)
endif()
if(GYRO_FUZZ)
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_tests.cmake)
endif()
if(GYRO_SANITIZE)
  include(${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/canary_tests.cmake)
else()
  include(${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer_test.cmake)
endif()
if(GYRO_SANITIZE)
  # the CLI tests (tests/cli) belong to the sanitizer subset too
  get_property(GYRO_DIR_TESTS DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS GYRO_DIR_TESTS)
    if(t MATCHES "^cli: ")
      set_property(TEST "${t}" APPEND PROPERTY LABELS sanitize)
    endif()
  endforeach()
endif()

