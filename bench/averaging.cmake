# issue 4: the averaged driver against direct integration, per μ (ctest -L bench)
add_executable(averaging_speedup averaging_speedup.cpp)
target_link_libraries(averaging_speedup PRIVATE gyro::gyro gyro_taylor gyro_warnings)
add_test(NAME "bench: averaging speed-up" COMMAND averaging_speedup --mu-min 1e-6 --csv
                                                 ${CMAKE_CURRENT_BINARY_DIR}/averaging_speedup.csv)
set_tests_properties("bench: averaging speed-up" PROPERTIES LABELS bench TIMEOUT 3600)
