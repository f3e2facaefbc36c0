# gyro without SUNDIALS: the header library on Eigen alone (models, DOP853, the analyses).
#   cmake -S examples/core-only -B build-core -DCMAKE_PREFIX_PATH=<gyro's install prefix>
cmake_minimum_required(VERSION 3.25)
project(gyro_core_example LANGUAGES CXX)
find_package(gyro 0.1 CONFIG REQUIRED COMPONENTS core)
add_executable(core_only main.cpp)
target_link_libraries(core_only PRIVATE gyro::core)
