find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)  # --config (cli/config.cpp)

# Every apps/commands/*.cpp registers one subcommand of `gyro` (a static initializer, hence an object
# library: the fuzz targets in tests/fuzz link the same objects as the executable, registrations included).
file(GLOB GYRO_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(gyro_cli_objects OBJECT cli/command.cpp cli/config.cpp ${GYRO_COMMAND_SOURCES})
target_include_directories(gyro_cli_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gyro_cli_objects PUBLIC gyro::gyro CLI11::CLI11 tomlplusplus::tomlplusplus gyro_warnings)
if(GYRO_FUZZ)
  target_compile_options(gyro_cli_objects PRIVATE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
endif()
add_executable(gyro_cli main.cpp)
set_target_properties(gyro_cli PROPERTIES OUTPUT_NAME gyro)
target_link_libraries(gyro_cli PRIVATE gyro_cli_objects)
install(TARGETS gyro_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
