# ctest's Python test (GYRO_BUILD_PYTHON, top-level CMakeLists.txt): `pip install .` into a build-local target and
# pytest on python/tests, with the project's .venv (scripts/setup.sh); it fails, never skips, without that venv.
# With the CLI built (GYRO_BUILD_APPS), the tests that compare with its CSV run against it.
set(GYRO_PYTHON_VENV ${PROJECT_SOURCE_DIR}/.venv/bin/python CACHE FILEPATH "The python of the venv that runs the Python tests")
set(cli_arg "")
if(TARGET gyro_cli)
  set(cli_arg $<TARGET_FILE:gyro_cli>)
endif()
add_test(NAME "python: pip install . and pytest python/tests"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${GYRO_PYTHON_VENV} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work ${cli_arg})
# the longest test of the default run (the package's build compiles the CLI's subcommands again, ~3 min on 2
# cores from a cold cache): a high COST makes ctest start it first, so the other tests run beside it
set_tests_properties("python: pip install . and pytest python/tests" PROPERTIES LABELS unit TIMEOUT 900 COST 10000)
# the full figure set (python -m gyro.figures, every PNG and SVG) and any other slow-marked case: its own work
# folder, so that it never races the default test's install
add_test(NAME "python: python -m gyro.figures writes every figure (slow)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${GYRO_PYTHON_VENV} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work-slow ${cli_arg})
set_tests_properties("python: python -m gyro.figures writes every figure (slow)" PROPERTIES
                     LABELS slow TIMEOUT 900 ENVIRONMENT GYRO_PYTEST_MARK=slow)
