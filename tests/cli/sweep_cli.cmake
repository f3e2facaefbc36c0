# `gyro sweep` (docs/sweep.md): the same bytes from every back end, rows equal to single runs, failing points as
# rows, spec errors that name the key and the line, --resume after an interrupt, merge's refusals.
set(SWEEP ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
set(SWEEP_OUT ${OUT}/sweep)
file(MAKE_DIRECTORY ${SWEEP_OUT})

function(gyro_sweep_test name)
  add_test(NAME "sweep: ${name}" COMMAND ${SWEEP}/sweep_test.sh ${ARGN})
  set_tests_properties("sweep: ${name}" PROPERTIES LABELS unit TIMEOUT 120)
endfunction()
gyro_sweep_test("one spec through --threads 1, --threads 2, two shards merged and mpirun -n 2 gives the same bytes"
                same-bytes ${GYRO} ${SWEEP_OUT}/same ${SWEEP} ${GYRO_SWEEP_MPIEXEC})
gyro_sweep_test("every row equals the single run of its point" single-run ${GYRO} ${SWEEP_OUT}/single ${SWEEP})
gyro_sweep_test("--resume after an interrupt completes to the same bytes" resume ${GYRO} ${SWEEP_OUT}/resume ${SWEEP})
gyro_sweep_test("the Monte Carlo draws follow their laws" laws ${GYRO} ${SWEEP_OUT}/laws ${SWEEP})
if(GYRO_SWEEP_MPIEXEC)
  # mpirun's start takes a few tenths of a second: a longer spec, interrupted later (slow: about 3 s)
  add_test(NAME "sweep: under mpirun an interrupt stops every rank and --resume completes to the same bytes"
           COMMAND ${CMAKE_COMMAND} -E env RESUME_SPEC=cardan_slow_mpi RESUME_AFTER=0.8
                   ${SWEEP}/sweep_test.sh resume ${GYRO} ${SWEEP_OUT}/resume-mpi ${SWEEP} ${GYRO_SWEEP_MPIEXEC})
  set_tests_properties("sweep: under mpirun an interrupt stops every rank and --resume completes to the same bytes"
                       PROPERTIES LABELS slow TIMEOUT 120)
endif()

gyro_cli_test("sweep: a failing point is a row with its message and the sweep goes on" 0 "^2 ok, points 1 and 2 bad_input$"
              -- sh -c "${GYRO} sweep --spec ${SWEEP}/failing_point.toml --out ${SWEEP_OUT}/fail.csv 2>/dev/null &&
                        grep -q '^1,-1,,,bad_input,\"mu: expected a finite value >= 0, got -1\"$' ${SWEEP_OUT}/fail.csv &&
                        grep -q '^2,abc,,,bad_input,Could not convert: --mu = abc$' ${SWEEP_OUT}/fail.csv &&
                        grep -q '^3,0.2,stable (three real roots),1.01[0-9]*,ok,$' ${SWEEP_OUT}/fail.csv &&
                        echo $(grep -c ',ok,$' ${SWEEP_OUT}/fail.csv) ok, points 1 and 2 bad_input 1>&2")
gyro_cli_test("sweep: a result the command does not report is the row's message" 0 "^1$"
              -- sh -c "${GYRO} sweep --spec ${SWEEP}/unknown_result.toml --out ${SWEEP_OUT}/unknown.csv 2>/dev/null &&
                        grep -c \"^0,0.1,,error,no result 'no_such_result' in fluid-top's summary (.*verdict.*) or last row (omega stable \" ${SWEEP_OUT}/unknown.csv 1>&2")
function(gyro_sweep_spec_error file regex)
  gyro_cli_test("sweep: a spec error names the key and the line (${file})" 2 "spec: expected a sweep spec .*${regex}"
                -- ${GYRO} sweep --spec ${SWEEP}/${file}.toml --out ${SWEEP_OUT}/x.csv)
endfunction()
gyro_sweep_spec_error(bad_grid_key "bad_grid_key.toml:7: \\[grid\\] 'omegaa' is not an option of gyrocompass")
gyro_sweep_spec_error(bad_fixed_key "bad_fixed_key.toml:5: \\[fixed\\] 'nuu' is not an option of gyrocompass")
gyro_sweep_spec_error(bad_range "bad_range.toml:4: \\[grid\\] 'omega' = '1.8:0.25:4': expected LO:HI:N")
gyro_sweep_spec_error(bad_law "bad_law.toml:6: \\[monte_carlo\\] 'beta0': expected \"uniform:LO:HI\", \"normal:MEAN:SD\" or \"log-uniform:LO:HI\", got 'gauss:0:0.1'")
gyro_sweep_spec_error(no_seed "no_seed.toml:3: \\[monte_carlo\\] has no 'seed'")
gyro_sweep_spec_error(bad_command "bad_command.toml:1: command 'gyrocompas' is not a subcommand")
gyro_sweep_spec_error(output_key "output_key.toml:4: \\[fixed\\] 'out': the sweep writes no file per point")
gyro_sweep_spec_error(unknown_top "unknown_top.toml:3: unknown key 'kepe'")
gyro_cli_test("sweep: merge refuses parts of another spec" 2 "merge: expected parts of one spec .* in '.*/other-a.csv'\\), got '.*/other-b.csv'"
              -- sh -c "${GYRO} sweep --spec ${SWEEP}/failing_point.toml --out ${SWEEP_OUT}/other-a.csv 2>/dev/null
                        ${GYRO} sweep --spec ${SWEEP}/atlas.toml --shard 8/8 --out ${SWEEP_OUT}/other-b.csv 2>/dev/null
                        exec ${GYRO} sweep merge ${SWEEP_OUT}/other-a.csv ${SWEEP_OUT}/other-b.csv --out ${SWEEP_OUT}/other.csv")
gyro_cli_test("sweep: merge reports the missing points" 1 "1092 points missing: 0-1091 \\(gyro sweep --resume"
              -- sh -c "${GYRO} sweep --spec ${SWEEP}/atlas.toml --shard 8/8 --out ${SWEEP_OUT}/part8.csv 2>/dev/null
                        exec ${GYRO} sweep merge ${SWEEP_OUT}/part8.csv --out ${SWEEP_OUT}/part8-merged.csv")
gyro_cli_test("sweep: --resume refuses the output of another spec" 2 "resume: expected an output of this spec"
              -- sh -c "${GYRO} sweep --spec ${SWEEP}/failing_point.toml --out ${SWEEP_OUT}/another.csv 2>/dev/null
                        exec ${GYRO} sweep --spec ${SWEEP}/atlas.toml --resume --out ${SWEEP_OUT}/another.csv")
# a point of `horizon --estimate-delta` keeps its summary (no report on the sweep's standard output): the kept
# delta_rad is the single run's to the last digit
file(WRITE ${SWEEP_OUT}/estimate.toml "command = \"horizon\"\nkeep = [\"delta_rad\", \"latitude_from\"]\n[fixed]\nestimate-delta = \"${SWEEP_OUT}/estimate-rec.csv\"\n[grid]\nlatitude-deg = [60]\n")
gyro_cli_test("sweep: a horizon --estimate-delta point keeps the estimate, nothing on standard output" 0 "^same delta, empty stdout$"
              -- sh -c "${GYRO} horizon --latitude-deg 60 --delta 2e-4 --tilt0-arcmin 1 --t-end 172800 --out ${SWEEP_OUT}/estimate-run.csv 2>/dev/null &&
                        cut -d, -f1,4 ${SWEEP_OUT}/estimate-run.csv > ${SWEEP_OUT}/estimate-rec.csv &&
                        ${GYRO} sweep --spec ${SWEEP_OUT}/estimate.toml --out ${SWEEP_OUT}/estimate.csv > ${SWEEP_OUT}/estimate.stdout 2>/dev/null &&
                        ${GYRO} horizon --estimate-delta ${SWEEP_OUT}/estimate-rec.csv --latitude-deg 60 --summary ${SWEEP_OUT}/estimate.json > /dev/null 2>&1 &&
                        d=$(sed -n 's/^  \"delta_rad\": \\(.*\\),$/\\1/p' ${SWEEP_OUT}/estimate.json) &&
                        grep -q \"^0,60,$d,--latitude-deg,ok,$\" ${SWEEP_OUT}/estimate.csv && [ ! -s ${SWEEP_OUT}/estimate.stdout ] &&
                        echo same delta, empty stdout 1>&2")
