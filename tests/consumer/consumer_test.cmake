# Installs gyro into a scratch prefix and builds tests/consumer/project against it, so the exported
# CMake package cannot silently break. (Skipped in the sanitizer build: the consumer is a plain build.)
if(NOT GYRO_SANITIZE)
  add_test(NAME "package: an external project builds against the installed gyro"
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer/project
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties("package: an external project builds against the installed gyro" PROPERTIES LABELS unit
                       TIMEOUT 600)
endif()
