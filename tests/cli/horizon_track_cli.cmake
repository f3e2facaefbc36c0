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

# `gyro horizon --helm FILE`: a commanded route (CommandedRoute) from a CSV of orders t,speed,course_deg
file(WRITE ${OUT}/helm_zigzag.csv "t,speed,course_deg\n600,8,20\n1200,8,-20\n1800,12,-20\n")
file(WRITE ${OUT}/helm_bad.csv "t,speed,course_deg\n600,8,20\n1200,x,-20\n")
gyro_cli_test("horizon: --helm runs a zig-zag with a speed change and keeps the ideal property" 0
              "max \\|tilt\\| \\[rad\\] +[0-9.]+e-(1[0-9]|[2-9][0-9])"
              --csv ${OUT}/helm1.csv 12 -- ${GYRO} horizon --speed 8 --helm ${OUT}/helm_zigzag.csv --t-end 3600
                 --out ${OUT}/helm1.csv)
gyro_cli_test("horizon: --helm names a malformed row by file and line" 2
              "helm: expected rows of numbers t, speed, course_deg \\(${OUT}/helm_bad.csv line 3\\), got '1200,x,-20'"
              -- ${GYRO} horizon --helm ${OUT}/helm_bad.csv --out ${OUT}/x.csv)
gyro_cli_test("horizon: --helm with a manoeuvre is refused" 2 "manoeuvre: expected none with --helm"
              -- ${GYRO} horizon --helm ${OUT}/helm_zigzag.csv --manoeuvre turn --out ${OUT}/x.csv)
