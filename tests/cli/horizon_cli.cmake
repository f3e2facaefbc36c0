# `gyro horizon`: the ideal property, the estimator, documented errors and valid CSV (included by
# cli_tests.cmake, which defines gyro_cli_test, GYRO and OUT).
if(NOT TARGET gyro_cli)
  return()
endif()
file(WRITE ${OUT}/horizon_malformed.csv "t,azimuth_error\n0,1e-3\nx,2e-3\n")
file(WRITE ${OUT}/horizon_nocolumn.csv "t,tilt_n\n0,1e-3\n")

# max |tilt| and max |azimuth error| below 1e-10 (printed as ...e-1x or smaller)
set(HZ_TINY "[0-9.]+e-(1[0-9]|[2-9][0-9])")
gyro_cli_test("horizon: a day at rest keeps the ideal property and writes 12 columns (8 + the 4 heading columns)" 0 "max \\|tilt\\| \\[rad\\] +${HZ_TINY}"
              --csv ${OUT}/hz1.csv 12 -- ${GYRO} horizon --latitude-deg 60 --t-end 86400 --out ${OUT}/hz1.csv)
gyro_cli_test("horizon: a turn on a great circle keeps the ideal property" 0 "max \\|azimuth error\\| \\[rad\\] +${HZ_TINY}"
              -- ${GYRO} horizon --latitude-deg 50 --speed 10 --route great-circle --manoeuvre turn --turn-angle-deg 120
                 --t-end 86400 --out ${OUT}/hz2.csv)
gyro_cli_test("horizon: a circulation and a speed change run" 0 "status +completed"
              -- sh -c "${GYRO} horizon --speed 10 --manoeuvre circulation --turn-rate-deg-s 0.5 --t-end 7200 --out ${OUT}/hz3.csv && ${GYRO} horizon --speed 5 --manoeuvre speed-change --speed-final 12 --t-end 7200 --out ${OUT}/hz4.csv")
gyro_cli_test("horizon: a 3-day run at one-minute output takes well under a second" 0 "wall time \\[s\\] +0\\.[0-9]"
              -- ${GYRO} horizon --delta 1e-4 --tilt0-arcmin 1 --t-end 259200 --out ${OUT}/hz5.csv)
# within 5e-7 of the true 2e-4 (the first-order theory's error is ~2e-7 here)
gyro_cli_test("horizon: --estimate-delta recovers delta from a simulated record" 0 "delta \\[rad\\] +0\\.000(199[5-9]|200[0-4])"
              -- sh -c "${GYRO} horizon --latitude-deg 60 --delta 2e-4 --tilt0-arcmin 1 --t-end 172800 --out ${OUT}/hz6.csv 2>/dev/null && ${GYRO} horizon --estimate-delta ${OUT}/hz6.csv --latitude-deg 60 1>&2")
gyro_cli_test("horizon: a record shorter than a node spacing is refused" 2 "record duration: expected at least one node spacing"
              -- sh -c "${GYRO} horizon --t-end 21600 --tilt0-arcmin 1 --out ${OUT}/hz7.csv 2>/dev/null && ${GYRO} horizon --estimate-delta ${OUT}/hz7.csv --latitude-deg 60")
gyro_cli_test("horizon: a malformed record names the line" 2 "horizon_malformed.csv line 3: expected a number in column 't', got 'x'"
              -- ${GYRO} horizon --estimate-delta ${OUT}/horizon_malformed.csv --latitude-deg 60)
gyro_cli_test("horizon: a record without azimuth_error is refused" 2 "expected a column named 'azimuth_error'"
              -- ${GYRO} horizon --estimate-delta ${OUT}/horizon_nocolumn.csv --latitude-deg 60)
gyro_cli_test("horizon: a missing record file is refused" 2 "estimate-delta: expected a readable CSV file"
              -- ${GYRO} horizon --estimate-delta ${OUT}/nonexistent.csv --latitude-deg 60)
gyro_cli_test("horizon: |latitude| >= 90 is rejected by name" 2 "latitude-deg: expected \\|latitude-deg\\| < 90, got 90"
              -- ${GYRO} horizon --latitude-deg 90 --out ${OUT}/x.csv)
gyro_cli_test("horizon: |latitude| >= 90 is rejected by the estimator too" 2 "latitude-deg: expected \\|latitude-deg\\| < 90, got -95"
              -- ${GYRO} horizon --estimate-delta ${OUT}/horizon_malformed.csv --latitude-deg -95)
gyro_cli_test("horizon: a negative duration is rejected by name" 2 "t-end: expected a finite value > 0, got -5"
              -- ${GYRO} horizon --t-end -5 --out ${OUT}/x.csv)
gyro_cli_test("horizon: a NaN delta is rejected by name" 2 "delta: expected a finite value, got nan"
              -- ${GYRO} horizon --delta nan --out ${OUT}/x.csv)
gyro_cli_test("horizon: a negative speed is rejected by name" 2 "speed: expected a finite value >= 0, got -3"
              -- ${GYRO} horizon --speed -3 --out ${OUT}/x.csv)
gyro_cli_test("horizon: an unknown manoeuvre is rejected" 2 "--manoeuvre: warp not in"
              -- ${GYRO} horizon --manoeuvre warp --out ${OUT}/x.csv)
gyro_cli_test("horizon: SIGINT stops the run, exits 130 and leaves a valid CSV" 130 "interrupted at t ="
              --csv ${OUT}/hz-int.csv 12 -- timeout --preserve-status -s INT 1 ${GYRO} horizon --t-end 1e9 --dt-out 1 --out ${OUT}/hz-int.csv)

# The estimator knows its limits (issue 14): the record's own latitude, a fixed base, a significant pulsation.
# Each test writes its own 2-day record (ctest may run them in any order, in parallel).
set(GYRO_RECORD60 "${GYRO} horizon --latitude-deg 60 --delta 2e-4 --tilt0-arcmin 1 --t-end 172800 2>/dev/null --out")
gyro_cli_test("horizon: --estimate-delta takes the record's own latitude" 0 "latitude from +the record"
              -- sh -c "${GYRO_RECORD60} ${OUT}/hz-own.csv && ${GYRO} horizon --estimate-delta ${OUT}/hz-own.csv 1>&2")
gyro_cli_test("horizon: --estimate-delta refuses a --latitude-deg other than the record's" 2
              "latitude-deg: expected the record's own latitude 60 deg \\(its latitude_deg column\\), or no --latitude-deg, got 30"
              -- sh -c "${GYRO_RECORD60} ${OUT}/hz-30.csv && ${GYRO} horizon --estimate-delta ${OUT}/hz-30.csv --latitude-deg 30")
gyro_cli_test("horizon: --estimate-delta needs a latitude when the record has none" 2
              "latitude-deg: expected the record's latitude \\(the record has no latitude_deg column\\), got none"
              -- sh -c "${GYRO_RECORD60} ${OUT}/hz-nolat0.csv && cut -d, -f1,4 ${OUT}/hz-nolat0.csv > ${OUT}/hz-nolat.csv && ${GYRO} horizon --estimate-delta ${OUT}/hz-nolat.csv")
gyro_cli_test("horizon: --estimate-delta refuses a record from a moving ship" 2
              "record: expected a fixed base \\(the latitude constant to 1e-7 rad.*got latitude 60.005.* deg at t = 60 s"
              -- sh -c "${GYRO} horizon --latitude-deg 60 --speed 10 --tilt0-arcmin 1 --t-end 172800 --out ${OUT}/hz-moving.csv 2>/dev/null && ${GYRO} horizon --estimate-delta ${OUT}/hz-moving.csv")
gyro_cli_test("horizon: --estimate-delta refuses pure noise (no significant pulsation)" 2
              "record: expected a significant pulsation .* got z = "
              -- sh -c "awk -f ${CMAKE_CURRENT_SOURCE_DIR}/cli/noise_record.awk > ${OUT}/hz-noise.csv && ${GYRO} horizon --estimate-delta ${OUT}/hz-noise.csv --latitude-deg 60")
