# `gyro cardan --curve`: the traced curves of seed 000 (kinematic, potential, energy trajectory) equal the
# library's, their CSVs have the documented columns, and bad input is a documented error (included by
# cli_tests.cmake, which defines gyro_cli_test, GYRO and OUT).
if(NOT TARGET gyro_cli OR NOT TARGET test_potential_trajectory)
  return()  # the sanitizer build has no analysis tests
endif()

gyro_cli_test("cardan --curve kinematic writes t,alpha,beta" 0 "max \\|Phi - its start value\\|"
              --csv ${OUT}/curve-k.csv 3 -- ${GYRO} cardan --curve kinematic --out ${OUT}/curve-k.csv)
gyro_cli_test("cardan --curve potential writes t,alpha,beta and keeps F" 0 "max \\|F/Omega - its start value\\| +[0-9.]+e-(1[0-9]|[2-9][0-9])"
              --csv ${OUT}/curve-p.csv 3 -- ${GYRO} cardan --curve potential --a 0.3 --out ${OUT}/curve-p.csv)
gyro_cli_test("cardan --curve energy writes alpha,beta" 0 "status +completed"
              --csv ${OUT}/curve-e.csv 2 -- ${GYRO} cardan --curve energy --push released --out ${OUT}/curve-e.csv)
gyro_cli_test("cardan --curve: an unknown curve is rejected by name" 2
              "curve: expected kinematic, potential or energy, got 'bogus'"
              -- ${GYRO} cardan --curve bogus --out ${OUT}/x.csv)
# mu = 1e-2, released at beta0 = 1.2: K < 0 all along grad F within 0.01 rad (no energy trajectory there)
gyro_cli_test("cardan --curve energy: a start without an energy trajectory is rejected by name" 2
              "curve: expected a start with a zero of K .* got 'energy' from \\(alpha0, beta0\\) = \\(0, 1.2\\)"
              -- ${GYRO} cardan --curve energy --Omega 100 --push released --alpha0 0 --beta0 1.2 --out ${OUT}/x.csv)
gyro_cli_test("cardan --curve: the averaged driver is rejected by name" 2 "driver: expected auto or dop853 with --curve"
              -- ${GYRO} cardan --curve kinematic --driver averaged --out ${OUT}/x.csv)
gyro_cli_test("cardan --curve: --marks is rejected by name" 2 "marks: expected no --marks with --curve"
              -- ${GYRO} cardan --curve potential --marks ${OUT}/m.csv --out ${OUT}/x.csv)

# The CLI's curves against the library's: the hidden case [.cli-curves] of test_potential_trajectory writes
# the curves from the library (the CLI's defaults: the start (0.3, 0.2), Omega 1e4, the compensating push, one
# return time, 1000 intervals, rtol 1e-10, atol 1e-12) into GYRO_CURVE_DIR; each curve from the CLI is compared
# with it cell by cell. Both run the same code with the same flags, so they agree to round-off; should the
# compiler contract differently in the two programs, DOP853's step sequence may change, which moves the states
# by the global error, ~10 rtol = 1e-9 relative: hence rtol 1e-9, atol 1e-11.
file(MAKE_DIRECTORY ${OUT}/curves)
add_test(NAME "cli: cardan --curve: the library's curves"
         COMMAND ${CMAKE_COMMAND} -E env GYRO_CURVE_DIR=${OUT}/curves $<TARGET_FILE:test_potential_trajectory> "[.cli-curves]")
set_tests_properties("cli: cardan --curve: the library's curves" PROPERTIES LABELS unit TIMEOUT 120
                     FIXTURES_SETUP gyro_cardan_curves)
foreach(curve kinematic potential energy)
  set(name "cli: cardan --curve ${curve} equals the library's")
  add_test(NAME "${name}"
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:gyro_cli> -DDIFF=$<TARGET_FILE:gyro_csv_diff>
                   -DEXPECTED=${OUT}/curves/${curve}.csv -DACTUAL=${OUT}/curve-${curve}.csv -DRTOL=1e-9 -DATOL=1e-11
                   "-DARGS=cardan;--curve;${curve}" -P ${PROJECT_SOURCE_DIR}/tests/golden/run_golden.cmake)
  set_tests_properties("${name}" PROPERTIES LABELS unit TIMEOUT 120 FIXTURES_REQUIRED gyro_cardan_curves)
endforeach()
