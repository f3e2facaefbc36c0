find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)  # --config (cli/config.cpp)

# Every apps/commands/*.cpp registers one subcommand of `gyro`.
file(GLOB GYRO_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(gyro_cli main.cpp cli/command.cpp cli/config.cpp ${GYRO_COMMAND_SOURCES})
set_target_properties(gyro_cli PROPERTIES OUTPUT_NAME gyro)
target_include_directories(gyro_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gyro_cli PRIVATE gyro::gyro gyro::taylor CLI11::CLI11 tomlplusplus::tomlplusplus gyro_warnings)
install(TARGETS gyro_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
