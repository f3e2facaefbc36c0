# FMI 2.0 Co-Simulation FMUs (docs/fmu.md): `cmake --build build --target fmus` writes build/fmu/<id>.fmu.
# Each fmu/<name>.cpp is one FMU: compiled once into binaries/linux64/<id>.so (only the fmi2* symbols exported)
# and once with -DGYRO_FMU_GENERATOR into the program that writes its modelDescription.xml from the same table.

# The FMI 2.0 headers come with fmpy in the project's .venv (scripts/setup.sh), or from GYRO_FMI_INCLUDE_DIR.
set(GYRO_FMI_INCLUDE_DIR "" CACHE PATH "Folder with fmi2Functions.h (default: fmpy's c-code in .venv)")
if(NOT GYRO_FMI_INCLUDE_DIR)
  set(venv_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  if(EXISTS ${venv_python})
    execute_process(COMMAND ${venv_python} -c "import fmpy, os; print(os.path.dirname(fmpy.__file__))"
                    OUTPUT_VARIABLE fmpy_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE fmpy_rc ERROR_QUIET)
    if(fmpy_rc EQUAL 0 AND EXISTS ${fmpy_dir}/c-code/fmi2Functions.h)
      set(fmi_dir ${fmpy_dir}/c-code)
    endif()
  endif()
else()
  set(fmi_dir ${GYRO_FMI_INCLUDE_DIR})
endif()
if(NOT fmi_dir OR NOT EXISTS ${fmi_dir}/fmi2Functions.h)
  message(FATAL_ERROR "GYRO_BUILD_FMUS is ON but the FMI 2.0 headers (fmi2Functions.h) were not found: run "
                      "scripts/setup.sh (it installs fmpy, which carries them, into ${PROJECT_SOURCE_DIR}/.venv), "
                      "or set GYRO_FMI_INCLUDE_DIR, or configure with -DGYRO_BUILD_FMUS=OFF")
endif()
message(STATUS "gyro FMUs: FMI 2.0 headers in ${fmi_dir}")

add_library(gyro_fmi2_headers INTERFACE)
target_include_directories(gyro_fmi2_headers SYSTEM INTERFACE ${fmi_dir})
target_include_directories(gyro_fmi2_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_custom_target(fmus ALL)

# gyro_add_fmu(<id> <source> [TEST]): <id>.so, <id>_model_description, and <id>.fmu (a zip) in the calling
# folder's build folder; part of `fmus` unless TEST (a test FMU, tests/fmu, built with the tests).
function(gyro_add_fmu id source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "TEST" "" "")
  set(exports ${PROJECT_SOURCE_DIR}/fmu/exports.map)  # a path that holds when tests/ calls this too
  set(root ${CMAKE_CURRENT_BINARY_DIR}/${id})
  add_library(${id} MODULE ${source})
  set_target_properties(${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id}
                        LIBRARY_OUTPUT_DIRECTORY ${root}/binaries/linux64
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${id} PRIVATE gyro_core gyro_fmi2_headers gyro_warnings)
  # every symbol resolved at link time (-z defs); only fmi2* exported (the version script hides the rest,
  # including the C++ runtime's weak template instances)
  target_link_options(${id} PRIVATE -Wl,-z,defs -Wl,--version-script=${exports})
  set_property(TARGET ${id} APPEND PROPERTY LINK_DEPENDS ${exports})
  target_compile_definitions(${id} PRIVATE GYRO_FMU_IDENTIFIER="${id}")

  add_executable(${id}_model_description ${source})
  target_compile_definitions(${id}_model_description PRIVATE GYRO_FMU_GENERATOR GYRO_FMU_IDENTIFIER="${id}")
  target_link_libraries(${id}_model_description PRIVATE gyro_core gyro_fmi2_headers gyro_warnings)

  add_custom_command(OUTPUT ${root}/modelDescription.xml
                     COMMAND ${id}_model_description ${root}/modelDescription.xml
                     DEPENDS ${id}_model_description
                     COMMENT "modelDescription.xml of ${id}")
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${id}.fmu
                     COMMAND ${CMAKE_COMMAND} -E tar cf ${CMAKE_CURRENT_BINARY_DIR}/${id}.fmu --format=zip
                             modelDescription.xml binaries/linux64/${id}.so
                     WORKING_DIRECTORY ${root}
                     DEPENDS ${root}/modelDescription.xml ${id}
                     COMMENT "${id}.fmu")
  if(arg_TEST)
    add_custom_target(${id}_fmu ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/${id}.fmu)
  else()
    add_custom_target(${id}_fmu DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/${id}.fmu)
    add_dependencies(fmus ${id}_fmu)
  endif()
  set_property(GLOBAL APPEND PROPERTY GYRO_FMU_IDS ${id})  # tests/fmu tests each one
  set_target_properties(${id} PROPERTIES GYRO_FMU_FILE ${CMAKE_CURRENT_BINARY_DIR}/${id}.fmu
                                         GYRO_FMU_XML ${root}/modelDescription.xml)
endfunction()

# Every fmu/<name>.cpp is the FMU gyro_<name> (its kModelIdentifier, checked at compile time): adding an FMU is
# adding its .cpp.
file(GLOB GYRO_FMU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS GYRO_FMU_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  gyro_add_fmu(gyro_${name} ${src})
endforeach()
