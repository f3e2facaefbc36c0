# `gyro horizon --earth sphere|wgs84`: the ellipsoid's manoeuvres keep the ideal property, its Schuler period and
# speed error are the ellipsoid's, and what it cannot do is refused by name (included by cli_tests.cmake, which
# defines gyro_cli_test, GYRO and OUT). The physics is tested in tests/models/earth_test.cpp.
if(NOT TARGET gyro_cli)
  return()
endif()
set(HZE_TINY "[0-9.]+e-(1[0-9]|[2-9][0-9])")
# a speed change and a 60° turn on WGS-84 (helm ramps): the ideal compass stays on r1 (tilt below 1e-10 rad) and
# its heading error is the closed-form speed error to DOP853's error at rtol 1e-11 over 2 h (below 1e-8 deg)
gyro_cli_test("horizon: --earth wgs84 keeps the ideal property through a speed change" 0 "max \\|tilt\\| \\[rad\\] +${HZE_TINY}"
              --csv ${OUT}/hze1.csv 12 -- ${GYRO} horizon --earth wgs84 --speed 5 --manoeuvre speed-change
                 --speed-final 12 --manoeuvre-start 600 --t-end 7200 --out ${OUT}/hze1.csv)
gyro_cli_test("horizon: --earth wgs84 turn: heading error = the ellipsoid's speed error" 0
              "max \\|heading error - speed error\\| \\[deg\\] +[0-9.]+e-(09|1[0-9])"
              -- ${GYRO} horizon --earth wgs84 --speed 10 --manoeuvre turn --turn-angle-deg -60 --manoeuvre-start 600
                 --t-end 7200 --out ${OUT}/hze2.csv)
# the Schuler period at 60° N: 2π √(√(MN)/γ) = 84.4698 min on WGS-84 (84.3913 on the sphere)
gyro_cli_test("horizon: --earth wgs84 reports the ellipsoid's Schuler period at the start latitude" 0
              "schuler period \\[min\\] +84\\.4698"
              -- ${GYRO} horizon --earth wgs84 --t-end 60 --out ${OUT}/hze3.csv)
gyro_cli_test("horizon: --earth names an unknown model" 2 "--earth: .*moon" -- ${GYRO} horizon --earth moon --t-end 60)
gyro_cli_test("horizon: --earth wgs84 refuses a great circle by name" 2
              "route: expected rhumb with --earth wgs84 .*, got 'great-circle'"
              -- ${GYRO} horizon --earth wgs84 --speed 10 --route great-circle --t-end 60 --out ${OUT}/x.csv)
gyro_cli_test("horizon: --earth wgs84 refuses a circulation by name" 2
              "manoeuvre: expected none, speed-change or turn with --earth wgs84, got 'circulation'"
              -- ${GYRO} horizon --earth wgs84 --speed 10 --manoeuvre circulation --t-end 60 --out ${OUT}/x.csv)
gyro_cli_test("horizon: --earth wgs84 refuses a turn of 180° or more by name" 2
              "turn-angle-deg: expected 0 < \\|turn-angle-deg\\| < 180 with --earth wgs84 .*, got 200"
              -- ${GYRO} horizon --earth wgs84 --speed 10 --manoeuvre turn --turn-angle-deg 200 --t-end 60 --out ${OUT}/x.csv)
