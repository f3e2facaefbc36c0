# A navigation simulator's view of gyro: find the installed package, link one target.
cmake_minimum_required(VERSION 3.25)
project(gyro_consumer LANGUAGES CXX)
find_package(gyro 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gyro::gyro)
