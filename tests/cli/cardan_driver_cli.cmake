# `gyro cardan --driver taylor|auto` (issue 13): the Taylor driver runs and says so; auto names the driver it
# picked for the tolerance; --marks on the Taylor driver gives DOP853's marked points; it fails like the others
# (exit 3, valid CSV).
gyro_cli_test("cardan --driver taylor runs and reports it" 0 "driver +taylor$" --csv ${OUT}/taylor.csv 6
              -- ${GYRO} cardan --driver taylor --t-end 0.05 --out ${OUT}/taylor.csv)
gyro_cli_test("cardan --driver auto picks taylor at a tight tolerance and says so" 0
              "driver +taylor \\(auto: fastest for this model at this tolerance\\)"
              -- ${GYRO} cardan --t-end 0.05 --rtol 1e-12 --out ${OUT}/auto-tight.csv)
gyro_cli_test("cardan --driver auto picks dop853 at a loose tolerance and says so" 0
              "driver +dop853 \\(auto: fastest for this model at this tolerance\\)"
              -- ${GYRO} cardan --t-end 0.05 --rtol 1e-6 --atol 1e-8 --out ${OUT}/auto-loose.csv)
# the marked points on the Taylor driver (the marked-point model's kernel, the event dF/dt in its DAG) are
# DOP853's: both at 1e-12 over ≲ 1.7e3 steps, each within ~1e-12 per step of the exact solution (≤ 2e-9 in t,
# α, β and |F| ≈ 9e3 relative), so rtol 1e-9, atol 4e-9; a missed or extra point shifts every row after it
if(NOT GYRO_SANITIZE)  # gyro_csv_diff is the golden tests' (tests/golden)
  gyro_cli_test("cardan --driver taylor with --marks writes DOP853's marked points" 0 "driver +taylor"
                -- sh -c "${GYRO} cardan --driver dop853 --push released --rtol 1e-12 --atol 1e-12 --t-end 0.05 --out ${OUT}/md.csv --marks ${OUT}/md-marks.csv 2>/dev/null && ${GYRO} cardan --driver taylor --push released --rtol 1e-12 --atol 1e-12 --t-end 0.05 --out ${OUT}/mt.csv --marks ${OUT}/mt-marks.csv && $<TARGET_FILE:gyro_csv_diff> ${OUT}/md-marks.csv ${OUT}/mt-marks.csv 1e-9 4e-9 1>&2")
endif()
gyro_cli_test("cardan --driver taylor: a solver failure exits 3 and leaves a valid CSV" 3
              "integrate_taylor failed with too many steps" --csv ${OUT}/taylor-fail.csv 6
              -- ${GYRO} cardan --driver taylor --max-steps 2000 --out ${OUT}/taylor-fail.csv)
# the averaged driver's micro-integrations: dop853 (default) or taylor, anything else refused by name
gyro_cli_test("cardan --driver averaged --micro-driver taylor runs and says so" 0 "micro: taylor"
              -- ${GYRO} cardan --driver averaged --micro-driver taylor --push released --revolutions 0.05 --out ${OUT}/avg-taylor.csv)
gyro_cli_test("cardan --micro-driver other than taylor or dop853 is rejected by name" 2
              "micro-driver: expected taylor or dop853, got 'rk4'"
              -- ${GYRO} cardan --driver averaged --micro-driver rk4 --out ${OUT}/x.csv)
