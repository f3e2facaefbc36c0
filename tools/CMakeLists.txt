# Build-time generators. gyro::taylor: the compiled Taylor kernels of gyro's models (include/gyro/ode/taylor.hpp),
# generated into the build tree by recording each model's rhs once (include/gyro/ode/taylor_codegen.hpp).
add_executable(gyro_taylor_generate taylor_generate.cpp)
target_link_libraries(gyro_taylor_generate PRIVATE gyro_core gyro_warnings)
set(GYRO_TAYLOR_KERNELS ${PROJECT_BINARY_DIR}/include/gyro/generated/taylor_kernels.hpp)
add_custom_command(OUTPUT ${GYRO_TAYLOR_KERNELS}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/include/gyro/generated
                   COMMAND gyro_taylor_generate ${GYRO_TAYLOR_KERNELS}
                   DEPENDS gyro_taylor_generate
                   COMMENT "Generating the Taylor kernels of gyro's models")
add_custom_target(gyro_taylor_kernels ALL DEPENDS ${GYRO_TAYLOR_KERNELS})
install(FILES ${GYRO_TAYLOR_KERNELS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyro/generated)
# link gyro::taylor to include gyro/generated/taylor_kernels.hpp: the dependency makes it exist first
add_library(gyro_taylor INTERFACE)
add_library(gyro::taylor ALIAS gyro_taylor)
target_link_libraries(gyro_taylor INTERFACE gyro_core)
add_dependencies(gyro_taylor gyro_taylor_kernels)
# gyro::taylor_lanes: the ensemble drivers' lane kernels (include/gyro/ode/taylor_lanes.hpp) of the Cardan gyro,
# compiled once for AVX2 and AVX-512 and chosen at run time; linked by what uses the ensemble drivers only
add_library(gyro_taylor_lanes STATIC ${PROJECT_SOURCE_DIR}/src/taylor_lanes_cardan.cpp)
add_library(gyro::taylor_lanes ALIAS gyro_taylor_lanes)
set_target_properties(gyro_taylor_lanes PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(gyro_taylor_lanes PUBLIC gyro_taylor PRIVATE gyro_warnings)
add_dependencies(gyro_taylor_lanes gyro_taylor_kernels)
# glibc's vector math library (libmvec: sin and cos of whole lanes), where there is one
find_library(GYRO_LIBMVEC mvec)
if(GYRO_LIBMVEC)
  target_link_libraries(gyro_taylor_lanes PRIVATE ${GYRO_LIBMVEC})
endif()
