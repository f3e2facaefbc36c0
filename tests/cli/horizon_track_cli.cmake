# `gyro horizon --trajectory FILE`: what is refused before a run, by name (included by cli_tests.cmake, which
# defines gyro_cli_test, GYRO and OUT). The replays themselves: tests/nmea/track_replay_test.py and
# tests/models/track_test.cpp.
if(NOT TARGET gyro_cli)
  return()
endif()
file(WRITE ${OUT}/track_noheader.csv "time,lat,lon\n0,60,5\n")
file(WRITE ${OUT}/track_short.csv "t,lat_deg,lon_deg\n0,60,5\n10,60.001,5\n20,60.002,5\n")
gyro_cli_test("horizon: --trajectory names a missing file" 2 "trajectory: expected a readable CSV or NMEA 0183 file, got '${OUT}/no-such.nmea'"
              -- ${GYRO} horizon --trajectory ${OUT}/no-such.nmea --out ${OUT}/x.csv)
gyro_cli_test("horizon: --trajectory names a CSV without the t, lat_deg, lon_deg columns" 2
              "trajectory: expected a CSV header with the columns t, lat_deg, lon_deg, got 'time,lat,lon'"
              -- ${GYRO} horizon --trajectory ${OUT}/track_noheader.csv --out ${OUT}/x.csv)
gyro_cli_test("horizon: --trajectory needs at least 4 fixes" 2 "trajectory: expected a log with at least 4 fixes .*, got 3"
              -- ${GYRO} horizon --trajectory ${OUT}/track_short.csv --out ${OUT}/x.csv)
gyro_cli_test("horizon: --trajectory with a manoeuvre is refused" 2
              "manoeuvre: expected none with --trajectory \\(the track is the motion\\), got 'turn'"
              -- ${GYRO} horizon --trajectory ${OUT}/track_short.csv --manoeuvre turn --out ${OUT}/x.csv)
gyro_cli_test("horizon: --track-smoothing-s must be > 0" 2 "track smoothing time: expected a finite value > 0, got -1"
              -- sh -c "printf 't,lat_deg,lon_deg\\n0,60,5\\n10,60.001,5\\n20,60.002,5\\n30,60.003,5\\n' > ${OUT}/track4.csv && ${GYRO} horizon --trajectory ${OUT}/track4.csv --track-smoothing-s -1 --out ${OUT}/x.csv")
