# The sweep benchmark (bench/sweep_bench.sh): points/s of `gyro sweep` on 1 and 2 threads and ranks, the parallel
# efficiency, and the sweep layer's overhead per point against a bare library loop (sweep_bare_loop).
if(NOT TARGET gyro_cli)
  return()
endif()
add_executable(sweep_bare_loop ${CMAKE_CURRENT_LIST_DIR}/sweep_bare_loop.cpp)
target_link_libraries(sweep_bare_loop PRIVATE gyro::gyro gyro_warnings)
add_test(NAME "bench: gyro sweep throughput, parallel efficiency and overhead"
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/sweep_bench.sh $<TARGET_FILE:gyro_cli> $<TARGET_FILE:sweep_bare_loop>
                 ${CMAKE_CURRENT_LIST_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep ${GYRO_SWEEP_MPIEXEC})
set_tests_properties("bench: gyro sweep throughput, parallel efficiency and overhead" PROPERTIES LABELS bench TIMEOUT 600)
