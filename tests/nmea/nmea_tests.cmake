# Navigation outputs read by independent software, with the project's .venv (scripts/setup.sh, packages in
# scripts/requirements.txt); like the FMU tests they fail, never skip, without it (tests/fmu/venv_python.sh).
#  - `gyro horizon --nmea`: every sentence parsed by pynmea2, checksums, CR LF, headings against the CSV, ROT
#    against the CSV's heading differences and its sign in starboard and port turns, SIGINT (nmea_test.py);
#  - `gyro horizon --nmea udp://127.0.0.1:PORT` on the loopback address (udp_test.py);
#  - `gyro horizon --trajectory` with generated NMEA 0183 and CSV logs, checked by pynmea2 (track_replay_test.py);
#  - gyro_horizon.fmu's heading outputs against `gyro horizon`'s heading columns in fmpy (heading_fmu.py).
if(NOT TARGET gyro_cli OR GYRO_SANITIZE)
  return()
endif()
set(GYRO_NMEA_PY ${CMAKE_CURRENT_SOURCE_DIR}/fmu/venv_python.sh ${PROJECT_SOURCE_DIR}/.venv/bin/python)
set(GYRO_NMEA_OUT ${CMAKE_CURRENT_BINARY_DIR}/nmea)
file(MAKE_DIRECTORY ${GYRO_NMEA_OUT})
add_test(NAME "nmea: gyro horizon's HDT, THS and ROT parse with pynmea2, equal the CSV's heading, ROT is its rate (+ to starboard)"
         COMMAND ${GYRO_NMEA_PY} ${CMAKE_CURRENT_SOURCE_DIR}/nmea/nmea_test.py $<TARGET_FILE:gyro_cli> ${GYRO_NMEA_OUT})
set_tests_properties("nmea: gyro horizon's HDT, THS and ROT parse with pynmea2, equal the CSV's heading, ROT is its rate (+ to starboard)"
                     PROPERTIES LABELS unit TIMEOUT 120)
if(GYRO_BUILD_FMUS AND TARGET gyro_horizon)
  get_target_property(GYRO_HORIZON_FMU gyro_horizon GYRO_FMU_FILE)
  add_test(NAME "nmea: gyro_horizon.fmu's heading outputs equal gyro horizon's heading columns"
           COMMAND ${GYRO_NMEA_PY} ${CMAKE_CURRENT_SOURCE_DIR}/nmea/heading_fmu.py ${GYRO_HORIZON_FMU}
                   $<TARGET_FILE:gyro_cli> ${GYRO_NMEA_OUT})
  set_tests_properties("nmea: gyro_horizon.fmu's heading outputs equal gyro horizon's heading columns"
                       PROPERTIES LABELS unit TIMEOUT 120)
endif()
# `gyro horizon --nmea udp://127.0.0.1:PORT`: datagrams received on the loopback address and parsed by pynmea2,
# headings equal to the CSV's, refused datagrams counted, malformed addresses named (udp_test.py)
add_test(NAME "nmea: gyro horizon's UDP sink sends a datagram per sentence to the loopback address, headings equal the CSV's"
         COMMAND ${GYRO_NMEA_PY} ${CMAKE_CURRENT_SOURCE_DIR}/nmea/udp_test.py $<TARGET_FILE:gyro_cli> ${GYRO_NMEA_OUT})
set_tests_properties("nmea: gyro horizon's UDP sink sends a datagram per sentence to the loopback address, headings equal the CSV's"
                     PROPERTIES LABELS unit TIMEOUT 120)
# `gyro horizon --trajectory`: generated NMEA and CSV logs of an analytic route (noisy, corrupted, with a gap)
# replayed against the route's compass (track_replay_test.py)
add_test(NAME "nmea: gyro horizon --trajectory replays a noisy NMEA log of a helm zig-zag with a speed change to the route's heading error; corrupted logs as documented"
         COMMAND ${GYRO_NMEA_PY} ${CMAKE_CURRENT_SOURCE_DIR}/nmea/track_replay_test.py $<TARGET_FILE:gyro_cli> ${GYRO_NMEA_OUT})
set_tests_properties("nmea: gyro horizon --trajectory replays a noisy NMEA log of a helm zig-zag with a speed change to the route's heading error; corrupted logs as documented"
                     PROPERTIES LABELS unit TIMEOUT 120)
