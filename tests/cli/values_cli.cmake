# Values (issue 14): empty strings, tolerances outside (0, 1), non-positive output intervals and non-finite
# states are refused, each naming the option as typed (included by cli_tests.cmake, which defines
# gyro_cli_test, GYRO and OUT). An empty argument cannot pass through a CMake list: those run under sh -c.
if(NOT TARGET gyro_cli)
  return()
endif()

# an empty value is no value (CLI11 read `--beta0 ''` as 0 and `--push ''` as "not given")
foreach(case "cardan;--beta0" "cardan;--t-end" "cardan;--push" "cardan;--max-steps" "gyrocompass;--mu"
             "gyrocompass;--p" "fluid-top;--A" "horizon;--latitude-deg" "horizon;--out")
  list(GET case 0 sub)
  list(GET case 1 opt)
  string(REGEX REPLACE "^--" "" name ${opt})
  gyro_cli_test("values: ${sub} ${opt} '' is refused by name" 2 "${name}: expected a value \\(an empty string is none\\), got ''"
                -- sh -c "${GYRO} ${sub} ${opt} '' --out ${OUT}/empty.csv")
endforeach()
gyro_cli_test("values: an empty value from \"$UNSET\" is refused" 2 "beta0: expected a value"
              -- sh -c "unset UNSET && ${GYRO} cardan --beta0 \"$UNSET\" --out ${OUT}/empty.csv")

# tolerances in (0, 1) (an absolute one may be 0)
gyro_cli_test("values: --rtol 1 --atol 1 is refused" 2 "rtol: expected a tolerance < 1, got 1"
              -- ${GYRO} cardan --rtol 1 --atol 1 --out ${OUT}/tol.csv)
gyro_cli_test("values: --atol 1 is refused" 2 "atol: expected a tolerance < 1, got 1"
              -- ${GYRO} cardan --atol 1 --out ${OUT}/tol.csv)
gyro_cli_test("values: --atol 0 is a pure relative tolerance" 0 "status +completed"
              -- ${GYRO} cardan --atol 0 --t-end 0.01 --out ${OUT}/tol0.csv)
gyro_cli_test("values: --micro-tol 1 is refused as typed" 2 "^gyro cardan: error: micro-tol: expected a tolerance < 1, got 1$"
              -- ${GYRO} cardan --driver averaged --micro-tol 1 --out ${OUT}/tol.csv)
gyro_cli_test("values: --micro-tol 1e308 is named --micro-tol, not rtol" 2 "^gyro cardan: error: micro-tol: expected"
              -- ${GYRO} cardan --driver averaged --micro-tol 1e308 --out ${OUT}/tol.csv)
gyro_cli_test("values: --macro-tol 2 is refused" 2 "macro-tol: expected a tolerance < 1, got 2"
              -- ${GYRO} cardan --driver averaged --macro-tol 2 --out ${OUT}/tol.csv)
gyro_cli_test("values: gyrocompass --rtol 1 is refused" 2 "rtol: expected a tolerance < 1, got 1"
              -- ${GYRO} gyrocompass --rtol 1 --out ${OUT}/tol.csv)
gyro_cli_test("values: gyrocompass trajectory --atol 5 is refused" 2 "atol: expected a tolerance < 1, got 5"
              -- ${GYRO} gyrocompass --t-end 10 --atol 5 --out ${OUT}/tol.csv)

# cardan --dt-out: nan, -1 and 0 are refused (they used to become the default)
foreach(v nan -1 0)
  gyro_cli_test("values: cardan --dt-out ${v} is refused" 2 "dt-out: expected a finite value > 0, got ${v}"
                -- ${GYRO} cardan --dt-out ${v} --out ${OUT}/dt.csv)
endforeach()
gyro_cli_test("values: cardan --curve potential --dt-out -1 is refused" 2 "dt-out: expected a finite value > 0, got -1"
              -- ${GYRO} cardan --curve potential --dt-out -1 --out ${OUT}/dt.csv)

# named as typed: --max-steps (the library calls it max_steps)
gyro_cli_test("values: --max-steps 0 is named as typed" 2 "^gyro cardan: error: max-steps: expected an integer >= 1, got 0$"
              -- ${GYRO} cardan --max-steps 0 --out ${OUT}/ms.csv)
gyro_cli_test("values: --max-steps 0 with the averaged driver" 2 "^gyro cardan: error: max-steps: expected an integer >= 1, got 0$"
              -- ${GYRO} cardan --driver averaged --max-steps 0 --out ${OUT}/ms.csv)

# a non-finite state stops the run: exit 3 naming the time, the rows before it kept, no NaN row written
gyro_cli_test("values: a non-finite state exits 3 naming the time" 3
              "solver failure: the run failed with a non-finite state at t = 0\\.00628"
              --csv ${OUT}/nan-state.csv 6 -- ${GYRO} cardan --rtol 0.9 --atol 0.9 --out ${OUT}/nan-state.csv)
gyro_cli_test("values: no NaN row reaches the CSV" 0 "^clean$"
              -- sh -c "${GYRO} cardan --rtol 0.9 --atol 0.9 --out ${OUT}/nan-state2.csv 2>/dev/null
                        [ $? = 3 ] && ! grep -qi nan ${OUT}/nan-state2.csv && echo clean 1>&2")

# gyrocompass: a frequency whose period overflows is named as typed (the library's message said "period")
gyro_cli_test("values: gyrocompass --omega 1e-308 is named --omega" 2
              "^gyro gyrocompass: error: omega: expected a circulation frequency whose period 2 pi/omega is finite"
              -- ${GYRO} gyrocompass --omega 1e-308 --out ${OUT}/w.csv)

# Values the options' ranges exclude, and options that would override each other silently (issue 14)
gyro_cli_test("values: horizon --tilt0-arcmin 10800 (an upside-down vertical) is refused" 2
              "tilt0-arcmin: expected \\|tilt0\\| < 5400 \\(90 deg\\), got 10800"
              -- ${GYRO} horizon --tilt0-arcmin 10800 --t-end 10 --out ${OUT}/x.csv)
gyro_cli_test("values: horizon --manoeuvre-start -100 is refused by name" 2
              "manoeuvre-start: expected a finite value >= 0, got -100"
              -- ${GYRO} horizon --manoeuvre turn --speed 10 --manoeuvre-start -100 --t-end 10 --out ${OUT}/x.csv)
gyro_cli_test("values: cardan --scenario earth with --P is a conflict, not a dropped option" 2
              "scenario: expected no --P with --scenario earth \\(it sets the instrument\\), got earth and --P 2"
              -- ${GYRO} cardan --scenario earth --P 2 --t-end 1 --out ${OUT}/x.csv)
gyro_cli_test("values: cardan --scenario earth with --Omega nan is a conflict" 2 "no --Omega with --scenario earth"
              -- ${GYRO} cardan --scenario earth --Omega nan --t-end 1 --out ${OUT}/x.csv)
gyro_cli_test("values: gyrocompass --mu with --mu-range is a conflict" 2 "--mu(-range)? excludes --mu"
              -- ${GYRO} gyrocompass --mu 0.2 --mu-range 0:0.3:4 --out ${OUT}/x.csv)
gyro_cli_test("values: gyrocompass physical options with --mu are a conflict" 2 "--(mu|speed-kn) excludes --(mu|speed-kn)"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 70 --p 0.02 --mu 0.1 --out ${OUT}/x.csv)
gyro_cli_test("values: fluid-top --omega with --omega-range is a conflict" 2 "--omega(-range)? excludes --omega"
              -- ${GYRO} fluid-top --omega 2 --omega-range 1:2:3 --out ${OUT}/x.csv)
gyro_cli_test("values: gyrocompass --threads 5000 is refused, not a std::terminate under a memory limit" 2
              "threads: expected an integer in 0..256 \\(0: all cores\\), got 5000"
              -- ${GYRO} gyrocompass --threads 5000 --out ${OUT}/x.csv)
gyro_cli_test("values: gyrocompass grids beyond 1e7 points are refused before anything is allocated" 2
              "omega-range x mu-range: expected at most 10000000 grid points in all .*got 100000000 points"
              -- ${GYRO} gyrocompass --omega-range 0.5:1:100000 --mu-range 0:0.3:1000 --out ${OUT}/x.csv)
gyro_cli_test("values: sweep --threads 0 is refused by name" 2 "threads: expected an integer in 1..256, got 0"
              -- ${GYRO} sweep --spec ${CMAKE_CURRENT_SOURCE_DIR}/../examples/sweeps/gyrocompass_atlas.toml --threads 0 --out ${OUT}/x.csv)
# messages name the option as typed, not the library's field (issue 14's defect list)
gyro_cli_test("values: horizon --rtol 1e308 is named --rtol, not atol_vector" 2 "^gyro horizon: error: rtol: expected a tolerance < 1, got 1e\\+308$"
              -- ${GYRO} horizon --rtol 1e308 --out ${OUT}/x.csv)
gyro_cli_test("values: horizon --speed 1e308 is named --speed, not t_end" 2
              "^gyro horizon: error: speed: expected a route that does not reach a pole within the run \\(--t-end 86400 s at --speed 1e\\+308 m/s\\), got 1e\\+308$"
              -- ${GYRO} horizon --speed 1e308 --out ${OUT}/x.csv)
gyro_cli_test("values: horizon --t-end past the pole is named --t-end" 2
              "^gyro horizon: error: t-end: expected a route that does not reach a pole within the run \\(--t-end 10000000 s at --speed 10 m/s\\), got 10000000$"
              -- ${GYRO} horizon --speed 10 --t-end 1e7 --out ${OUT}/x.csv)
