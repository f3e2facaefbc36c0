# libFuzzer targets (GYRO_FUZZ: the sanitizer build with clang; ASan + UBSan as for every sanitizer test).
# Each target has a seed corpus under tests/fuzz/corpus/<target>/, where every input that once found a bug
# stays as a regression input. ctest runs, in the sanitizer pass of the default run:
#   "fuzz: <target> corpus"  every corpus input once (the regressions);
#   "fuzz: <target> 15 s"    15 s of fuzzing from the corpus (new inputs go to the build folder only; the three
#                            targets' 45 s are the default run's fuzz budget);
# and with -L slow, "fuzz: <target> 10 min". A finding fails the test; libFuzzer writes the input to
# build-sanitize/fuzz/<target>-crash-* (or leak-, timeout-, oom-): add it to the corpus with the fix. A target
# with a dictionary (fuzz/<target>.dict: option names and telling values) is given it with -dict.
set(GYRO_FUZZ_TARGETS config azimuth_record cli_args)
set(GYRO_FUZZ_FLAGS -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1)
foreach(target IN LISTS GYRO_FUZZ_TARGETS)
  set(exe gyro_fuzz_${target})
  add_executable(${exe} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${target}_fuzz.cpp)
  target_compile_options(${exe} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_link_libraries(${exe} PRIVATE gyro_cli_objects)
  add_dependencies(gyro_tests ${exe})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
  set(work ${CMAKE_BINARY_DIR}/fuzz/${target}-corpus)
  file(MAKE_DIRECTORY ${work})
  set(prefix -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz/${target}-)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${target}.dict)
    list(APPEND prefix -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${target}.dict)
  endif()
  add_test(NAME "fuzz: ${target} corpus" COMMAND ${exe} ${GYRO_FUZZ_FLAGS} ${prefix} -runs=0 ${corpus})
  add_test(NAME "fuzz: ${target} 15 s" COMMAND ${exe} ${GYRO_FUZZ_FLAGS} ${prefix} -max_total_time=15 ${work} ${corpus})
  add_test(NAME "fuzz: ${target} 10 min" COMMAND ${exe} ${GYRO_FUZZ_FLAGS} ${prefix} -max_total_time=600 ${work} ${corpus})
  set_tests_properties("fuzz: ${target} corpus" "fuzz: ${target} 15 s" PROPERTIES LABELS "sanitize;fuzz")
  set_tests_properties("fuzz: ${target} 10 min" PROPERTIES LABELS "slow;fuzz")
  # ASan's leak check at exit, as in every sanitizer test; a report fails the test
  set_tests_properties("fuzz: ${target} corpus" "fuzz: ${target} 15 s" "fuzz: ${target} 10 min" PROPERTIES
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1" FAIL_REGULAR_EXPRESSION "ERROR: (Address|Leak)Sanitizer|runtime error:")
endforeach()
