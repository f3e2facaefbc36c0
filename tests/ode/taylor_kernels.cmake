# The Taylor kernels of the test models, generated at build time for test_taylor (tests/ode/taylor_test.cpp).
if(TARGET test_taylor)
  add_executable(test_taylor_generate ${CMAKE_CURRENT_LIST_DIR}/taylor_generate_test_models.cpp)
  target_link_libraries(test_taylor_generate PRIVATE gyro_core gyro_warnings)
  target_include_directories(test_taylor_generate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(GYRO_TAYLOR_TEST_KERNELS ${CMAKE_CURRENT_BINARY_DIR}/generated/taylor_test_kernels.hpp)
  add_custom_command(OUTPUT ${GYRO_TAYLOR_TEST_KERNELS}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
                     COMMAND test_taylor_generate ${GYRO_TAYLOR_TEST_KERNELS}
                     DEPENDS test_taylor_generate
                     COMMENT "Generating the Taylor kernels of the test models")
  add_custom_target(test_taylor_kernels DEPENDS ${GYRO_TAYLOR_TEST_KERNELS})
  add_dependencies(test_taylor test_taylor_kernels)
  target_include_directories(test_taylor PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(test_taylor PRIVATE gyro_taylor)
endif()
# the ensemble drivers' tests use the compiled lane kernels (gyro::taylor_lanes)
if(TARGET test_taylor)
  target_link_libraries(test_taylor PRIVATE gyro_taylor_lanes)
endif()
if(TARGET test_taylor_ensemble)
  add_dependencies(test_taylor_ensemble test_taylor_kernels)
  target_include_directories(test_taylor_ensemble PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(test_taylor_ensemble PRIVATE gyro_taylor gyro_taylor_lanes)
endif()
