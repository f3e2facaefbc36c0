# The extension module gyro._gyro (nanobind) and its type stubs: the one description of both of its builds,
#   `pip install .` (python/CMakeLists.txt, scikit-build-core): installed into the wheel (component python);
#   the project's Release build with GYRO_BUILD_PYTHON (python/tests/CMakeLists.txt): into a package folder of
#   the build tree, which ctest's pytest imports, from the objects the CLI is linked from (no second compile).
# Needs the target gyro_cli_objects (apps/) and GYRO_PYTHON_PACKAGE_DIR, the folder the module, its stubs and
# py.typed go to. Python_EXECUTABLE, when set, picks the Python (the venv's; scikit-build-core sets it).
find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)
# nanobind's CMake package from that Python's nanobind (the venv's, or the wheel's build requirements)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_VARIABLE GYRO_NANOBIND_DIR
                OUTPUT_STRIP_TRAILING_WHITESPACE)
find_package(nanobind CONFIG REQUIRED HINTS "${GYRO_NANOBIND_DIR}")

set(GYRO_PYTHON_DIR ${CMAKE_CURRENT_LIST_DIR})
# the CLI's objects (with their registrations of the subcommands) go into the shared module: position-independent.
# In the Release build the executable gyro links the same objects (measured: no change in its speed, README).
set_property(TARGET gyro_cli_objects PROPERTY POSITION_INDEPENDENT_CODE ON)

# NOMINSIZE: -O3 as the CLI's Release build, not nanobind's default -Os (the integrations are the hot path;
# neither changes a number: no -ffast-math, no FMA contraction on x86-64's baseline ISA)
nanobind_add_module(_gyro NOMINSIZE
  ${GYRO_PYTHON_DIR}/src/module.cpp ${GYRO_PYTHON_DIR}/src/command.cpp ${GYRO_PYTHON_DIR}/src/cardan.cpp
  ${GYRO_PYTHON_DIR}/src/horizon.cpp ${GYRO_PYTHON_DIR}/src/gyrocompass.cpp ${GYRO_PYTHON_DIR}/src/analysis.cpp)
set_target_properties(_gyro PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GYRO_PYTHON_PACKAGE_DIR})
target_include_directories(_gyro PRIVATE ${GYRO_PYTHON_DIR}/src)
target_link_libraries(_gyro PRIVATE gyro_cli_objects)
target_compile_options(_gyro PRIVATE -Wall -Wextra)
# every translation unit parses nanobind, its Eigen casters and Eigen: once, as a precompiled header
target_precompile_headers(_gyro PRIVATE <nanobind/nanobind.h> <nanobind/ndarray.h> <nanobind/eigen/dense.h>
                          <nanobind/stl/string.h> <nanobind/stl/optional.h> <Eigen/Dense>)

install(TARGETS _gyro LIBRARY DESTINATION gyro COMPONENT python)

# type stubs (nanobind's stubgen) next to the module; a failure leaves the package without them, not broken
option(GYRO_PYTHON_STUBS "Generate gyro/_gyro.pyi with nanobind's stubgen" ON)
if(GYRO_PYTHON_STUBS)
  nanobind_add_stub(_gyro_stub MODULE _gyro OUTPUT ${GYRO_PYTHON_PACKAGE_DIR}/_gyro.pyi
                    PYTHON_PATH $<TARGET_FILE_DIR:_gyro> DEPENDS _gyro MARKER_FILE ${GYRO_PYTHON_PACKAGE_DIR}/py.typed)
  # the subcommands' functions (gyro/_commands.py), whose signatures are made from the CLI's options at import:
  # their stub from the module imported beside the built extension
  nanobind_add_stub(_commands_stub MODULE _commands OUTPUT ${GYRO_PYTHON_PACKAGE_DIR}/_commands.pyi
                    PYTHON_PATH $<TARGET_FILE_DIR:_gyro> ${GYRO_PYTHON_DIR}/gyro DEPENDS _gyro _gyro_stub)
  install(FILES ${GYRO_PYTHON_PACKAGE_DIR}/_gyro.pyi ${GYRO_PYTHON_PACKAGE_DIR}/_commands.pyi
                ${GYRO_PYTHON_PACKAGE_DIR}/py.typed DESTINATION gyro COMPONENT python)
endif()
