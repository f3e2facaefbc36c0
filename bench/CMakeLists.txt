# Benchmarks: each registered with ctest under the label `bench`, which the default run
# (ctest -LE "bench|slow") skips; `ctest -L bench` runs them.

# issue 7: nutation throughput of the Cardan gyro, gyro's drivers against plain CVODE and Boost.Odeint
find_package(Boost 1.74 REQUIRED)
add_executable(nutation_throughput nutation_throughput.cpp)
target_link_libraries(nutation_throughput PRIVATE gyro::gyro gyro::taylor gyro::taylor_lanes Boost::headers gyro_warnings)
# issue 13: heyoka, from the project's venv (scripts/setup.sh bench), as a co-process (bench/heyoka_nutation.py)
target_compile_definitions(nutation_throughput PRIVATE GYRO_BENCH_PYTHON="${PROJECT_SOURCE_DIR}/.venv/bin/python"
                           GYRO_BENCH_HEYOKA_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/heyoka_nutation.py")
add_test(NAME "bench: nutation throughput" COMMAND nutation_throughput --scaling --csv
                                                   ${CMAKE_CURRENT_BINARY_DIR}/nutation_throughput.csv)
set_tests_properties("bench: nutation throughput" PROPERTIES LABELS bench TIMEOUT 3600)

# the other benchmarks: every bench/<name>.cmake registers its own (add_executable, add_test, LABELS bench)
file(GLOB GYRO_BENCH_MODULES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(module IN LISTS GYRO_BENCH_MODULES)
  include(${module})
endforeach()
