# Command-line behaviour: exit statuses, messages that name the offending option and value, and CSV
# output that stays valid when a run fails or is interrupted.
if(NOT TARGET gyro_cli)
  return()
endif()
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(GYRO $<TARGET_FILE:gyro_cli>)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${OUT})

function(gyro_cli_test name status regex)
  add_test(NAME "cli: ${name}" COMMAND ${EXPECT} ${status} "${regex}" ${ARGN})
  set_tests_properties("cli: ${name}" PROPERTIES LABELS unit TIMEOUT 120)
endfunction()

gyro_cli_test("--version prints the version" 0 "^gyro ${PROJECT_VERSION}$" -- sh -c "${GYRO} --version 1>&2")
gyro_cli_test("a direct run writes a valid CSV" 0 "status +completed" --csv ${OUT}/ok.csv 6
              -- ${GYRO} cardan --t-end 0.05 --out ${OUT}/ok.csv)
gyro_cli_test("the earth scenario runs and reports its driver" 0 "driver +taylor \\(auto"
              -- ${GYRO} cardan --scenario earth --t-end 1 --out ${OUT}/earth.csv)
gyro_cli_test("Omega = 0 is rejected by name" 2 "Omega: expected a rotor rate != 0, got 0"
              -- ${GYRO} cardan --Omega 0 --out ${OUT}/x.csv)
gyro_cli_test("|beta0| >= pi/2 is rejected by name" 2 "beta0: expected \\|beta0\\| < pi/2, got 1.7"
              -- ${GYRO} cardan --beta0 1.7 --out ${OUT}/x.csv)
gyro_cli_test("omega <= 0 is rejected by name" 2 "omega: expected a finite value > 0, got -1"
              -- ${GYRO} cardan --omega -1 --out ${OUT}/x.csv)
gyro_cli_test("f(beta) <= 0 somewhere is rejected" 2 "Q: expected f\\(beta\\) = Q - R sin\\^2\\(beta\\) > 0"
              -- ${GYRO} cardan --Q 1 --R 1.2 --out ${OUT}/x.csv)
gyro_cli_test("a NaN parameter is rejected by name" 2 "P: expected a finite value, got nan"
              -- ${GYRO} cardan --P nan --out ${OUT}/x.csv)
gyro_cli_test("a malformed value names the option" 2 "--P = abc" -- ${GYRO} cardan --P abc)
gyro_cli_test("an unknown option is rejected" 2 "--frobnicate" -- ${GYRO} cardan --frobnicate 1)
gyro_cli_test("an unknown driver lists the valid ones" 2 "driver: expected one of dop853, cvode-adams"
              -- ${GYRO} cardan --driver rk4 --out ${OUT}/x.csv)
gyro_cli_test("a negative tolerance is rejected by name" 2 "rtol: expected a finite value > 0, got -1"
              -- ${GYRO} cardan --rtol -1 --out ${OUT}/x.csv)
gyro_cli_test("a solver failure names the solver's diagnosis" 3 "solver failure: integrate_dop853 failed with too many steps"
              -- ${GYRO} cardan --driver dop853 --max-steps 2000 --out ${OUT}/fail0.csv)
gyro_cli_test("a solver failure exits 3 and leaves a valid CSV" 3 "run stopped at t = .* complete rows written"
              --csv ${OUT}/fail.csv 6 -- ${GYRO} cardan --driver dop853 --max-steps 2000 --out ${OUT}/fail.csv)
gyro_cli_test("SIGINT stops the run, exits 130 and leaves a valid CSV" 130 "interrupted at t ="
              --csv ${OUT}/int.csv 6 -- timeout --preserve-status -s INT 1 ${GYRO} cardan --Omega 1e5 --revolutions 50 --dt-out 1e-4 --out ${OUT}/int.csv)
gyro_cli_test("the marked points CSV has the documented columns" 0 "marked points, first kind"
              --csv ${OUT}/marks.csv 5 -- ${GYRO} cardan --push released --t-end 0.05 --out ${OUT}/m.csv --marks ${OUT}/marks.csv)
gyro_cli_test("the averaged driver writes the marked trajectory and the marked points" 0 "macro steps"
              --csv ${OUT}/avg.csv 6 -- ${GYRO} cardan --driver averaged --Omega 1e4 --out ${OUT}/avg.csv --marks ${OUT}/avg-marks.csv)
gyro_cli_test("the averaged driver's marks CSV is valid" 0 "fallback +none"
              --csv ${OUT}/avg-marks2.csv 5 -- ${GYRO} cardan --driver averaged --Omega 1e4 --out ${OUT}/avg2.csv --marks ${OUT}/avg-marks2.csv)
gyro_cli_test("an unknown macro method is rejected" 2 "macro: expected paper or adaptive, got 'euler'"
              -- ${GYRO} cardan --driver averaged --macro euler --out ${OUT}/x.csv)
gyro_cli_test("too few micro cycles are rejected by name" 2 "micro-cycles: expected an integer in 2..100, got 1"
              -- ${GYRO} cardan --driver averaged --micro-cycles 1 --out ${OUT}/x.csv)
gyro_cli_test("the averaged driver says when it falls back to direct integration" 0 "fallback +(no first-kind marked point|the first-kind marked points do not come once)"
              -- ${GYRO} cardan --driver averaged --push compensating --Omega 1e3 --out ${OUT}/avg3.csv)
# the README's Earth day: averaged over the whole day, no fallback (a fallback would integrate 9.3e7 cycles
# directly and hit --max-steps, so a regression fails in seconds, not minutes)
gyro_cli_test("the averaged Earth day needs no fallback" 0 "fallback +none"
              --csv ${OUT}/earth-avg.csv 6 -- ${GYRO} cardan --scenario earth --driver averaged --t-end 86164 --max-steps 2000000 --out ${OUT}/earth-avg.csv)
gyro_cli_test("a non-positive micro tolerance is rejected by name" 2 "micro-tol: expected a finite value > 0, got 0"
              -- ${GYRO} cardan --driver averaged --micro-tol 0 --out ${OUT}/x.csv)

# the other subcommands' CLI tests live beside this file as tests/cli/<name>_cli.cmake
file(GLOB GYRO_CLI_SNIPPETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_cli.cmake)
foreach(snippet IN LISTS GYRO_CLI_SNIPPETS)
  include(${snippet})
endforeach()
