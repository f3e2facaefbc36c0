# A navigation simulator's view of gyro: find the installed package, link one target.
#   cmake -S examples/simulator -B build-sim -DCMAKE_PREFIX_PATH=<gyro's install prefix>
cmake_minimum_required(VERSION 3.25)
project(gyro_simulator_example LANGUAGES CXX)
find_package(gyro 0.1 CONFIG REQUIRED)
add_executable(simulator main.cpp)
target_link_libraries(simulator PRIVATE gyro::gyro)
