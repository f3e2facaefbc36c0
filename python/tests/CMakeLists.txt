# ctest's Python tests (GYRO_BUILD_PYTHON, top-level CMakeLists.txt), with the project's .venv (scripts/setup.sh);
# they fail, never skip, without that venv. With the CLI built (GYRO_BUILD_APPS), the tests that compare with its
# CSV run against it.
#   the package of this build tree: the module built here from the CLI's own objects (python/module.cmake, the same
#     description as the wheel's) and python/gyro/*.py, staged in <build>/python/gyro; pytest on python/tests;
#   the wheel (label slow): `pip install .` from the repository (pyproject.toml, scikit-build-core,
#     python/CMakeLists.txt: what users do) into a build-local target, and a subset of pytest on it.
set(GYRO_PYTHON_VENV ${PROJECT_SOURCE_DIR}/.venv/bin/python CACHE FILEPATH "The python of the venv that runs the Python tests")
if(NOT TARGET gyro_cli_objects)
  message(FATAL_ERROR "GYRO_BUILD_PYTHON needs GYRO_BUILD_APPS (the module links the CLI's subcommands)")
endif()
if(NOT EXISTS ${GYRO_PYTHON_VENV})
  message(FATAL_ERROR "GYRO_BUILD_PYTHON: ${GYRO_PYTHON_VENV} is missing: run scripts/setup.sh (it creates .venv with"
                      " numpy, scipy, pytest, nanobind and scikit-build-core, which the Python tests need)")
endif()
set(Python_EXECUTABLE ${GYRO_PYTHON_VENV})
set(GYRO_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python)
set(GYRO_PYTHON_PACKAGE_DIR ${GYRO_PYTHON_PACKAGE}/gyro)
include(${PROJECT_SOURCE_DIR}/python/module.cmake)
# the pure-Python part beside the module, copied at build time (an edit is picked up by the next build)
file(GLOB GYRO_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/gyro/*.py)
set(staged "")
foreach(py IN LISTS GYRO_PYTHON_SOURCES)
  get_filename_component(name ${py} NAME)
  add_custom_command(OUTPUT ${GYRO_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py} ${GYRO_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${py})
  list(APPEND staged ${GYRO_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(gyro_python_package ALL DEPENDS ${staged})
add_dependencies(gyro_python_package _gyro)

set(cli_arg "")
if(TARGET gyro_cli)
  set(cli_arg $<TARGET_FILE:gyro_cli>)
endif()
set(RUN ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${GYRO_PYTHON_VENV} ${PROJECT_SOURCE_DIR})
add_test(NAME "python: pytest python/tests on the build's package" COMMAND ${RUN} ${CMAKE_CURRENT_BINARY_DIR}/work ${cli_arg})
# a high COST makes ctest start the longest tests first, so the other tests run beside them
set_tests_properties("python: pytest python/tests on the build's package" PROPERTIES
                     LABELS unit TIMEOUT 900 COST 9000 ENVIRONMENT GYRO_PYTHON_PACKAGE=${GYRO_PYTHON_PACKAGE})
# the wheel, built as users build it (label slow: it cannot fit the default run's time). Its compile is the CLI's
# subcommands again (position-independent, no MPI) and the bindings, with pyproject.toml's Release flags: in a
# clean-clone default run it took all of the Release ctest's 370 s (2 cores, the other tests beside it); a Debug
# wheel is no cheaper (305 s) and its module is not bit for bit the CLI's. The default run keeps the
# wheel's CMake description (python/CMakeLists.txt, python/module.cmake) configuring, below, and the module's
# description building, above. The subset: the stubs (the wheel's own files), the errors' messages and exit
# statuses, and the identity with the CLI's CSV.
add_test(NAME "python: pip install . builds the wheel; it imports and passes the stub, error and identity tests (slow)"
         COMMAND ${RUN} ${CMAKE_CURRENT_BINARY_DIR}/work-wheel ${cli_arg})
set_tests_properties("python: pip install . builds the wheel; it imports and passes the stub, error and identity tests (slow)"
                     PROPERTIES LABELS slow TIMEOUT 1200
                     ENVIRONMENT "GYRO_PYTEST_FILES=test_stubs.py test_errors.py test_cli_identical.py")
# the wheel's CMake project (what scikit-build-core configures for `pip install .`) configures: its options, the
# project below it, nanobind found from the venv (seconds; the build is the slow test above)
add_test(NAME "python: the wheel's CMake project (python/CMakeLists.txt) configures"
         COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/python -B ${CMAKE_CURRENT_BINARY_DIR}/work-configure
                 -G Ninja -DSKBUILD=ON -DPython_EXECUTABLE=${GYRO_PYTHON_VENV})
set_tests_properties("python: the wheel's CMake project (python/CMakeLists.txt) configures" PROPERTIES
                     LABELS unit TIMEOUT 120)
# the full figure set (python -m gyro.figures, every PNG and SVG) and any other slow-marked case, on the build's
# package: its own work folder
add_test(NAME "python: python -m gyro.figures writes every figure (slow)"
         COMMAND ${RUN} ${CMAKE_CURRENT_BINARY_DIR}/work-slow ${cli_arg})
set_tests_properties("python: python -m gyro.figures writes every figure (slow)" PROPERTIES
                     LABELS slow TIMEOUT 900 ENVIRONMENT "GYRO_PYTEST_MARK=slow;GYRO_PYTHON_PACKAGE=${GYRO_PYTHON_PACKAGE}")
