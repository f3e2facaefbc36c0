# The gyrocompass stability-chart benchmark (include from bench/CMakeLists.txt; built only with GYRO_BUILD_BENCH).
find_package(Threads REQUIRED)
add_executable(bench_stability_chart ${CMAKE_CURRENT_LIST_DIR}/bench_stability_chart.cpp)
target_link_libraries(bench_stability_chart PRIVATE gyro::gyro gyro_taylor gyro_warnings Threads::Threads)
add_test(NAME "bench: gyrocompass stability chart" COMMAND bench_stability_chart)
set_tests_properties("bench: gyrocompass stability chart" PROPERTIES LABELS bench)
