# A ship simulator that owns its loop and steps gyro's horizon compass on its own clock.
#   cmake -S examples/ship-simulator -B build-ship -DCMAKE_PREFIX_PATH=<gyro's install prefix>
cmake_minimum_required(VERSION 3.25)
project(gyro_ship_simulator_example LANGUAGES CXX)
find_package(gyro 0.1 CONFIG REQUIRED COMPONENTS core)
add_executable(ship_simulator main.cpp)
target_link_libraries(ship_simulator PRIVATE gyro::core)
