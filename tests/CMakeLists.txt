find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main compiled once. Every tests/<area>/<name>_test.cpp is its own executable
# test_<name> (so one area builds and runs without the others), registered with ctest case by case.
# [.slow] cases are hidden from the default run; `ctest -L slow` runs them.
add_library(gyro_catch_main OBJECT catch_main.cpp)
target_link_libraries(gyro_catch_main PUBLIC Catch2::Catch2)
add_custom_target(gyro_tests)

file(GLOB_RECURSE GYRO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS GYRO_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" name ${name})
  set(exe test_${name})
  add_executable(${exe} ${src} $<TARGET_OBJECTS:gyro_catch_main>)
  target_link_libraries(${exe} PRIVATE gyro::gyro Catch2::Catch2 gyro_warnings)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(gyro_tests ${exe})
  catch_discover_tests(${exe} TEST_SPEC "~[.]" TEST_PREFIX "${name}: " PROPERTIES LABELS unit)
  add_test(NAME "${name}: slow cases" COMMAND ${exe} "[.slow]")
  set_tests_properties("${name}: slow cases" PROPERTIES LABELS slow SKIP_RETURN_CODE 4)
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer_test.cmake OPTIONAL)
