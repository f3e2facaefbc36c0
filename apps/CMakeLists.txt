find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)  # --config (cli/config.cpp)

# Every apps/commands/*.cpp registers one subcommand of `gyro` (a static initializer, hence an object
# library: the fuzz targets in tests/fuzz link the same objects as the executable, registrations included).
file(GLOB GYRO_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_library(gyro_cli_objects OBJECT cli/command.cpp cli/config.cpp cli/sweep_spec.cpp ${GYRO_COMMAND_SOURCES})
target_include_directories(gyro_cli_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gyro_cli_objects PUBLIC gyro::gyro gyro::taylor CLI11::CLI11 tomlplusplus::tomlplusplus gyro_warnings)
if(GYRO_FUZZ)
  target_compile_options(gyro_cli_objects PRIVATE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
endif()
add_executable(gyro_cli main.cpp)
set_target_properties(gyro_cli PROPERTIES OUTPUT_NAME gyro)
target_link_libraries(gyro_cli PRIVATE gyro_cli_objects)
install(TARGETS gyro_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The MPI back end of `gyro sweep` (docs/sweep.md), in the same executable: GYRO_WITH_MPI ON requires MPI (configure
# fails without it), AUTO uses it when found, OFF leaves it out. MPI is initialised only when `gyro sweep` runs
# under a launcher, so no other run talks to MPI.
set(GYRO_WITH_MPI AUTO CACHE STRING "MPI back end of gyro sweep: ON (required), AUTO (when found) or OFF")
set_property(CACHE GYRO_WITH_MPI PROPERTY STRINGS ON AUTO OFF)
if(GYRO_WITH_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
elseif(GYRO_WITH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
endif()
if(NOT GYRO_WITH_MPI STREQUAL "OFF" AND MPI_CXX_FOUND)
  target_sources(gyro_cli_objects PRIVATE cli/sweep_mpi.cpp)
  # the C API only; PUBLIC, so whatever links the objects (the executable, the fuzz targets) links MPI too
  target_compile_definitions(gyro_cli_objects PUBLIC GYRO_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_libraries(gyro_cli_objects PUBLIC MPI::MPI_CXX)
  set(GYRO_SWEEP_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "the MPI launcher of the sweep's tests")
else()
  set(GYRO_SWEEP_MPIEXEC "" CACHE INTERNAL "the MPI launcher of the sweep's tests")
endif()
