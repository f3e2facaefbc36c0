# `gyro cardan --driver taylor|auto` (issue 13): the Taylor driver runs and says so; auto names the driver it
# picked for the tolerance; the Taylor driver refuses --marks by name and fails like the others (exit 3, valid CSV).
gyro_cli_test("cardan --driver taylor runs and reports it" 0 "driver +taylor$" --csv ${OUT}/taylor.csv 6
              -- ${GYRO} cardan --driver taylor --t-end 0.05 --out ${OUT}/taylor.csv)
gyro_cli_test("cardan --driver auto picks taylor at a tight tolerance and says so" 0
              "driver +taylor \\(auto: fastest for this model at this tolerance\\)"
              -- ${GYRO} cardan --t-end 0.05 --rtol 1e-12 --out ${OUT}/auto-tight.csv)
gyro_cli_test("cardan --driver auto picks dop853 at a loose tolerance and says so" 0
              "driver +dop853 \\(auto: fastest for this model at this tolerance\\)"
              -- ${GYRO} cardan --t-end 0.05 --rtol 1e-6 --atol 1e-8 --out ${OUT}/auto-loose.csv)
gyro_cli_test("cardan --driver taylor with --marks is rejected by name" 2 "driver: expected not taylor with --marks"
              -- ${GYRO} cardan --driver taylor --push released --out ${OUT}/x.csv --marks ${OUT}/xm.csv)
gyro_cli_test("cardan --driver taylor: a solver failure exits 3 and leaves a valid CSV" 3
              "integrate_taylor failed with too many steps" --csv ${OUT}/taylor-fail.csv 6
              -- ${GYRO} cardan --driver taylor --max-steps 2000 --out ${OUT}/taylor-fail.csv)
