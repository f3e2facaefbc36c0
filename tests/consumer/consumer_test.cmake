# The exported CMake package, as a user meets it: gyro is installed into a scratch prefix once (a fixture),
# then three projects are configured, built and run against it:
#   - examples/simulator (gyro::gyro: DOP853 and CVODE);
#   - examples/ship-simulator (gyro::core: a 1 Hz loop stepping the horizon compass with helm orders);
#   - examples/core-only (gyro::core) with SUNDIALS made unfindable, checking that no SUNDIALS header was
#     read and no SUNDIALS library is linked;
#   - the README's library snippet, its cmake and cpp blocks extracted from README.md as they stand.
# (Not in the sanitizer build: these are plain builds of what a user compiles.)
set(GYRO_CONSUMER_WORK ${CMAKE_CURRENT_BINARY_DIR}/consumer)
set(GYRO_CONSUMER_RUN ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${GYRO_CONSUMER_WORK}
                      -DREPO=${PROJECT_SOURCE_DIR})
set(GYRO_CONSUMER_SCRIPT -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)  # -D arguments must come before -P
add_test(NAME "package: gyro installs into a scratch prefix" COMMAND ${GYRO_CONSUMER_RUN} -DSTEP=install ${GYRO_CONSUMER_SCRIPT})
set_tests_properties("package: gyro installs into a scratch prefix" PROPERTIES LABELS unit TIMEOUT 120
                     FIXTURES_SETUP gyro_installed)
foreach(step IN ITEMS simulator ship-simulator core-only readme)
  set(title_simulator "package: examples/simulator builds against the installed gyro::gyro and runs")
  set(title_ship-simulator "package: examples/ship-simulator steps the horizon compass at 1 Hz; it stays ideal and equals the route API")
  set(title_core-only "package: examples/core-only links gyro::core alone, without SUNDIALS headers or libraries")
  set(title_readme "package: the README's library snippet compiles as written and runs")
  add_test(NAME "${title_${step}}" COMMAND ${GYRO_CONSUMER_RUN} -DSTEP=${step} ${GYRO_CONSUMER_SCRIPT})
  # each configures and compiles a project (20-90 s): a COST makes ctest start them early, beside the Python tests
  set_tests_properties("${title_${step}}" PROPERTIES LABELS unit TIMEOUT 600 FIXTURES_REQUIRED gyro_installed
                       COST 5000)
endforeach()
