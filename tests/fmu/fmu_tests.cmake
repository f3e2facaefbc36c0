# The FMUs (fmu/, docs/fmu.md): fmpy's validation, fmpy's simulation against the CLI, the stepper's invariance
# under the communication step, the C ABI (dlopen: instances, FMU states, errors), and the shared libraries'
# dependencies and exports. The Python tests run with the project's .venv (scripts/setup.sh) and fail, never
# skip, without it.
if(NOT GYRO_BUILD_FMUS OR GYRO_SANITIZE)
  return()
endif()
set(GYRO_FMU_DIR ${PROJECT_BINARY_DIR}/fmu)
set(GYRO_FMU_PY ${CMAKE_CURRENT_SOURCE_DIR}/fmu/venv_python.sh ${PROJECT_SOURCE_DIR}/.venv/bin/python)
set(GYRO_FMU_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/fmu)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fmu)

function(gyro_fmu_test name timeout)
  add_test(NAME "fmu: ${name}" COMMAND ${ARGN})
  set_tests_properties("fmu: ${name}" PROPERTIES LABELS unit TIMEOUT ${timeout})
endfunction()

# a test FMU with an input: the core's input path (fmu_abi.cpp)
gyro_add_fmu(gyro_test_forced ${GYRO_FMU_TESTS}/forced_oscillator.cpp TEST)

# every FMU of fmu/CMakeLists.txt (gyro_add_fmu), the ones added later included, and the test FMU
get_property(GYRO_FMU_IDS GLOBAL PROPERTY GYRO_FMU_IDS)
foreach(id IN LISTS GYRO_FMU_IDS)
  get_target_property(fmu_file ${id} GYRO_FMU_FILE)
  gyro_fmu_test("${id}.fmu passes fmpy's validation, with units and descriptions" 60
                ${GYRO_FMU_PY} ${GYRO_FMU_TESTS}/fmu_validate.py ${fmu_file})
  gyro_fmu_test("${id}.so needs only the C/C++ runtimes and exports only fmi2*" 60
                ${CMAKE_COMMAND} -DSO=$<TARGET_FILE:${id}> -P ${GYRO_FMU_TESTS}/fmu_elf_check.cmake)
endforeach()

if(TARGET gyro_cli)
  gyro_fmu_test("gyro_cardan.fmu in fmpy reproduces gyro cardan's CSV" 120
                ${GYRO_FMU_PY} ${GYRO_FMU_TESTS}/fmu_vs_cli.py cardan ${GYRO_FMU_DIR}/gyro_cardan.fmu
                $<TARGET_FILE:gyro_cli> ${CMAKE_CURRENT_BINARY_DIR}/fmu)
  gyro_fmu_test("gyro_gyrocompass.fmu in fmpy reproduces gyro gyrocompass --t-end's CSV" 120
                ${GYRO_FMU_PY} ${GYRO_FMU_TESTS}/fmu_vs_cli.py gyrocompass ${GYRO_FMU_DIR}/gyro_gyrocompass.fmu
                $<TARGET_FILE:gyro_cli> ${CMAKE_CURRENT_BINARY_DIR}/fmu)
endif()
if(TARGET gyro_cli)
  gyro_fmu_test("gyro_horizon.fmu: held inputs reproduce gyro horizon's CSV over a day; a 1 s zig-zag keeps the ideal compass ideal; a bad input is refused by name" 180
                ${GYRO_FMU_PY} ${GYRO_FMU_TESTS}/horizon_fmu.py ${GYRO_FMU_DIR}/gyro_horizon.fmu
                $<TARGET_FILE:gyro_cli> ${CMAKE_CURRENT_BINARY_DIR}/fmu)
endif()
gyro_fmu_test("gyro_cardan.fmu: 600 steps of 1 s end where one step of 600 s does" 60
              ${GYRO_FMU_PY} ${GYRO_FMU_TESTS}/fmu_step_invariance.py ${GYRO_FMU_DIR}/gyro_cardan.fmu)

# the C ABI, dlopen'ed from the build tree (not part of the *_test.cpp glob: it needs the FMUs built)
add_executable(test_fmu_abi ${GYRO_FMU_TESTS}/fmu_abi.cpp $<TARGET_OBJECTS:gyro_catch_main>)
target_link_libraries(test_fmu_abi PRIVATE Catch2::Catch2 gyro_fmi2_headers gyro_warnings ${CMAKE_DL_LIBS})
foreach(id cardan gyrocompass horizon test_forced)
  string(TOUPPER ${id} ID)
  get_target_property(fmu_xml gyro_${id} GYRO_FMU_XML)
  target_compile_definitions(test_fmu_abi PRIVATE GYRO_${ID}_SO="$<TARGET_FILE:gyro_${id}>" GYRO_${ID}_XML="${fmu_xml}")
endforeach()
add_dependencies(test_fmu_abi fmus gyro_test_forced_fmu)
add_dependencies(gyro_tests test_fmu_abi)
catch_discover_tests(test_fmu_abi TEST_PREFIX "fmu: " PROPERTIES LABELS unit TIMEOUT 60)
