# `gyro gyrocompass` and `gyro fluid-top`: documented errors and valid CSV (include after cli_tests.cmake,
# which defines gyro_cli_test, GYRO and OUT).
if(NOT TARGET gyro_cli)
  return()
endif()
gyro_cli_test("gyrocompass: one point writes 19 columns" 0 "verdict +stable"
              --csv ${OUT}/gc1.csv 19 -- ${GYRO} gyrocompass --out ${OUT}/gc1.csv)
gyro_cli_test("gyrocompass: the combination tongue is missed by (4.1)" 0 "criterion \\(4.1\\) \\(insufficient\\) +stable"
              -- ${GYRO} gyrocompass --omega 1.1 --out ${OUT}/gc2.csv)
gyro_cli_test("gyrocompass: a grid with --series writes 23 columns" 0 "points +12"
              --csv ${OUT}/gc3.csv 23 -- ${GYRO} gyrocompass --omega-range 0.7:1.3:4 --mu-range 0:0.2:3 --series --out ${OUT}/gc3.csv)
gyro_cli_test("gyrocompass: --resonances lists the tongues" 0 "tongues found +3"
              -- ${GYRO} gyrocompass --omega-range 0.25:2:400 --resonances --out ${OUT}/gc4.csv)
gyro_cli_test("gyrocompass: the paper's example runs from physical options" 0 "nu \\[rad/s\\] +0.00124088"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 70 --p 0.02 --out ${OUT}/gc5.csv)
gyro_cli_test("gyrocompass: nu <= 0 is rejected by name" 2 "nu: expected a finite value > 0, got 0"
              -- ${GYRO} gyrocompass --nu 0 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: omega <= 0 is rejected by name" 2 "omega: expected a finite value > 0, got -1"
              -- ${GYRO} gyrocompass --omega -1 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: a NaN mu is rejected by name" 2 "mu: expected a finite value, got nan"
              -- ${GYRO} gyrocompass --mu nan --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: |latitude| >= 90 is rejected by name" 2 "latitude_deg: expected \\|latitude_deg\\| < 90, got 90"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 90 --p 0.02 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: a zero circulation period is rejected by name" 2 "circulation_min: expected a finite value > 0, got 0"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 0 --latitude-deg 70 --p 0.02 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: partial physical options are rejected" 2 "speed-kn: expected --speed-kn, --circulation-min and --latitude-deg together"
              -- ${GYRO} gyrocompass --speed-kn 30 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: a malformed range is rejected by name" 2 "omega-range: expected LO:HI:N"
              -- ${GYRO} gyrocompass --omega-range 1:0.5:3 --out ${OUT}/x.csv)
gyro_cli_test("fluid-top: the default top is stable and writes 10 columns" 0 "stable \\(three real roots\\)"
              --csv ${OUT}/ft.csv 10 -- ${GYRO} fluid-top --out ${OUT}/ft.csv)
gyro_cli_test("fluid-top: A <= 0 is rejected by name" 2 "A: expected a finite value > 0, got 0"
              -- ${GYRO} fluid-top --A 0 --out ${OUT}/x.csv)
gyro_cli_test("fluid-top: --omega 1e-100 gives no verdict on a NaN discriminant" 2
              "expected values whose cubic has a finite discriminant, got a discriminant of -?nan with R/omega\\^2 = [0-9.]+e\\+[0-9]+"
              -- ${GYRO} fluid-top --omega 1e-100 --out ${OUT}/x.csv)
# a grid point whose analysis fails is a row saying so (status, message), and the grid goes on (exit 0 with a
# warning): at mu = 5e199 and 1e200 DOP853's first step underflows; the mu = 0 row is the single run's row
gyro_cli_test("gyrocompass: a failing grid point is a row with its status and message, the others right" 0
              "^2 rows solver_failure, the ok row is the single run's, 2 of 3 points failed$"
              --csv ${OUT}/gcf.csv 19
              -- sh -c "${GYRO} gyrocompass --mu-range 0:1e200:3 --out ${OUT}/gcf.csv --summary ${OUT}/gcf.json 2>${OUT}/gcf.err || exit 1
                        ${GYRO} gyrocompass --mu 0 --out ${OUT}/gcf1.csv 2>/dev/null || exit 1
                        n=$(awk -F, 'NR > 2 && $18 == \"solver_failure\" && $5 == \"nan\" && $19 ~ /^integrate_dop853 failed with step size too small/' ${OUT}/gcf.csv | wc -l)
                        [ \"$(sed -n 2p ${OUT}/gcf.csv)\" = \"$(sed -n 2p ${OUT}/gcf1.csv)\" ] || exit 1
                        grep -q '\"points_failed\": 2,' ${OUT}/gcf.json || exit 1
                        echo \"$n rows solver_failure, the ok row is the single run's, $(grep -o '2 of 3 points failed' ${OUT}/gcf.err)\" 1>&2")
gyro_cli_test("gyrocompass: a single point's failure is the run's (exit 3)" 3 "solver failure: integrate_dop853 failed with step size too small"
              -- ${GYRO} gyrocompass --mu 1e200 --out ${OUT}/gcf2.csv)
