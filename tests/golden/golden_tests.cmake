# One golden CSV per subcommand (tests/golden/*.csv): the CLI's output on a fixed case, compared cell by cell
# within a tolerance that follows from the run's own error, so a change of the numbers cannot pass unnoticed
# while another compiler's round-off does. Regenerate after an intended change with
#   GYRO_UPDATE_GOLDEN=1 ctest --test-dir build -R golden     (and review the diff)
if(NOT TARGET gyro_cli)
  return()
endif()
add_executable(gyro_csv_diff ${CMAKE_CURRENT_SOURCE_DIR}/golden/csv_diff.cpp)
target_link_libraries(gyro_csv_diff PRIVATE gyro_warnings)
add_dependencies(gyro_tests gyro_csv_diff)
set(GYRO_GOLDEN_OUT ${CMAKE_CURRENT_BINARY_DIR}/golden)
file(MAKE_DIRECTORY ${GYRO_GOLDEN_OUT})

# gyro_golden_test(NAME RTOL ATOL ARGS...): `gyro ARGS... --out <actual>` against tests/golden/NAME.csv; columns in
# other units get their own absolute tolerance from GYRO_GOLDEN_COLUMN_ATOL ("column=atol;..."), set around the call
function(gyro_golden_test name rtol atol)
  add_test(NAME "golden: ${name}"
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:gyro_cli> -DDIFF=$<TARGET_FILE:gyro_csv_diff>
                   -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/golden/${name}.csv -DACTUAL=${GYRO_GOLDEN_OUT}/${name}.csv
                   -DRTOL=${rtol} -DATOL=${atol} "-DCOLUMN_ATOL=${GYRO_GOLDEN_COLUMN_ATOL}" "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_golden.cmake)
  set_tests_properties("golden: ${name}" PROPERTIES LABELS unit TIMEOUT 120)
endfunction()

# Cardan gyro, default parameters, 0.05 s at rtol 1e-10: a different round-off changes the step sequence, so
# states agree to the global error, ~100 rtol = 1e-8 relative; the first-integral residual is itself
# round-off of order rtol |F| ~ 1e-10, hence atol 1e-9.
gyro_golden_test(cardan 1e-8 1e-9 cardan --t-end 0.05 --dt-out 0.005 --rtol 1e-10 --atol 1e-12)
# Gyrocompass stability over a 5 x 3 (omega, mu) grid with the O(mu^2) series, away from mu = 0 (where the
# multipliers collide and move as the square root of any perturbation). W is integrated at rtol 1e-12: its
# invariants agree to ~1e-10, the multipliers off collisions to ~1e-9; verdicts and kinds must be equal.
gyro_golden_test(gyrocompass 1e-7 1e-7 gyrocompass --omega-range 0.5:1.5:5 --mu-range 0.05:0.25:3 --series)
# Gyrohorizoncompass, imbalance 1e-4 from the quasi-steady start, 10 m/s with a 90 degree turn, 3 h at rtol 1e-11:
# tilts and azimuth error (~1e-4 rad) agree to ~1e3 rtol relative over the run. The run's own error against an
# rtol 1e-14 reference is 1.3e-10 rad in azimuth_error (the turn's kinks cost accuracy); another compiler's
# round-off changes the step sequence and so that error by its own size: atol 5e-10 rad for the components that
# pass through zero. The heading columns are in degrees: the same 5e-10 rad is 2.9e-8 deg (heading_error_deg's own
# error against the reference is 1.2e-9 deg).
set(GYRO_GOLDEN_COLUMN_ATOL "indicated_heading_deg=3e-8;true_heading_deg=3e-8;heading_error_deg=3e-8;speed_error_deg=3e-8")
gyro_golden_test(horizon 1e-7 5e-10 horizon --speed 10 --manoeuvre turn --manoeuvre-start 1800 --delta 1e-4
                 --start steady --t-end 10800 --dt-out 900)
unset(GYRO_GOLDEN_COLUMN_ATOL)
# Fluid-filled top over a spin-rate grid through the stability boundary: closed-form coefficients and the
# eigenvalues of a 3x3 companion matrix, accurate to ~1e-14 relative; roots at a double root (the boundary)
# move as the square root of round-off, so the grid avoids it and atol 1e-9 covers the imaginary parts near 0.
gyro_golden_test(fluid-top 1e-10 1e-9 fluid-top --omega-range 0.5:4:8)
