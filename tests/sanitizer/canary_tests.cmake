# The sanitizer pass is live: each canary must be caught, with the sanitizer's own report in its output.
add_executable(gyro_sanitizer_canary ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/canary.cpp)
target_link_libraries(gyro_sanitizer_canary PRIVATE gyro_warnings)
add_dependencies(gyro_tests gyro_sanitizer_canary)
add_test(NAME "sanitizer: AddressSanitizer reports a heap buffer overflow" COMMAND gyro_sanitizer_canary heap-overflow)
set_tests_properties("sanitizer: AddressSanitizer reports a heap buffer overflow" PROPERTIES LABELS "unit;sanitize"
                     PASS_REGULAR_EXPRESSION "AddressSanitizer: heap-buffer-overflow"
                     FAIL_REGULAR_EXPRESSION "no sanitizer report")
add_test(NAME "sanitizer: UndefinedBehaviorSanitizer reports a signed overflow" COMMAND gyro_sanitizer_canary
                                                                                        signed-overflow)
set_tests_properties("sanitizer: UndefinedBehaviorSanitizer reports a signed overflow" PROPERTIES
                     LABELS "unit;sanitize" PASS_REGULAR_EXPRESSION "runtime error: signed integer overflow"
                     FAIL_REGULAR_EXPRESSION "no sanitizer report")
