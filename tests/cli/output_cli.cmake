# The output layer (issue 14, apps/cli/output.hpp): outputs checked before the run, an existing --out untouched
# by a refused run, collisions refused, whole rows only, every write checked (exit 4 naming the file and the
# errno text), the JSON summary atomic, versioned, with every option, and removed at the start of a run
# (included by cli_tests.cmake, which defines gyro_cli_test, EXPECT, GYRO and OUT).
if(NOT TARGET gyro_cli)
  return()
endif()
file(MAKE_DIRECTORY ${OUT}/output)
set(O ${OUT}/output)

# an existing --out survives a run refused for a bad option, whichever is found first
foreach(case "max-steps;--max-steps 0" "micro-cycles;--driver averaged --micro-cycles 1"
             "marks;--marks ${O}/no/such/dir/m.csv" "summary;--summary ${O}/no/such/dir/s.json"
             "beta0;--beta0 ''" "rtol;--rtol 1 --atol 1" "dt-out;--dt-out nan")
  list(GET case 0 what)
  list(GET case 1 args)
  gyro_cli_test("output: an existing --out survives a run refused for --${what}" 0 "^kept$"
                -- sh -c "echo keep > ${O}/keep-${what}.csv
                          ${GYRO} cardan ${args} --out ${O}/keep-${what}.csv 2>/dev/null
                          [ $? = 2 ] && [ \"$(cat ${O}/keep-${what}.csv)\" = keep ] && echo kept 1>&2")
endforeach()

# (a list's semicolons would split a command: the scripts below separate their commands by line ends)

# collisions
gyro_cli_test("output: --out and --marks on the same file are refused" 2
              "marks: expected an output of its own \\(--out already writes '.*same.csv'\\)"
              -- ${GYRO} cardan --out ${O}/same.csv --marks ${O}/same.csv)
gyro_cli_test("output: the same file by two spellings is refused" 2 "marks: expected an output of its own"
              -- ${GYRO} cardan --out ${O}/same2.csv --marks ${O}/../output/./same2.csv)
gyro_cli_test("output: --out - and --marks - are refused" 2
              "marks: expected an output of its own \\(--out already writes to standard output\\), got '-'"
              -- ${GYRO} cardan --out - --marks -)
gyro_cli_test("output: --marks - with the default --out - is refused" 2 "marks: expected an output of its own"
              -- ${GYRO} cardan --marks -)
gyro_cli_test("output: --summary on the CSV is refused" 2 "summary: expected an output of its own"
              -- ${GYRO} gyrocompass --out ${O}/gc.csv --summary ${O}/gc.csv)
gyro_cli_test("output: a directory for --out is refused" 2 "out: expected a writable file, got '${O}' \\(Is a directory\\)"
              -- ${GYRO} fluid-top --out ${O})
gyro_cli_test("output: an empty --summary is refused" 2 "summary: expected a value \\(an empty string is none\\), got ''"
              -- sh -c "${GYRO} cardan --summary '' --out ${O}/x.csv")

# write errors: exit 4 and a message naming the file and the errno text
foreach(sub "cardan;--t-end 0.01" "gyrocompass;" "fluid-top;" "horizon;--t-end 600")
  list(GET sub 0 name)
  list(GET sub 1 args)
  separate_arguments(args)
  gyro_cli_test("output: ${name} --summary /dev/full exits 4 naming the file" 4
                "I/O error: writing '/dev/full' failed: No space left on device"
                -- ${GYRO} ${name} ${args} --out ${O}/full-${name}.csv --summary /dev/full)
endforeach()
gyro_cli_test("output: --out /dev/full exits 4 naming the file" 4 "I/O error: writing '/dev/full' failed: No space left on device"
              -- ${GYRO} cardan --t-end 0.01 --out /dev/full)
gyro_cli_test("output: a full standard output exits 4" 4 "I/O error: writing standard output failed: No space left on device"
              -- sh -c "${GYRO} gyrocompass > /dev/full")
# a file-size limit (ulimit -f, in 512-byte blocks): a non-zero exit, the file named, whole rows only
gyro_cli_test("output: a file-size limit exits 4 and leaves whole rows" 4 "I/O error: writing '.*limited.csv' failed: File too large"
              --csv ${O}/limited.csv 6
              -- sh -c "ulimit -f 100 && exec ${GYRO} cardan --Omega 1e4 --revolutions 5 --dt-out 1e-5 --out ${O}/limited.csv")
gyro_cli_test("output: a file-size limit on --marks" 4 "I/O error: writing '.*limited-marks.csv' failed: File too large"
              --csv ${O}/limited-marks.csv 5
              -- sh -c "ulimit -f 40 && exec ${GYRO} cardan --push released --Omega 1e4 --revolutions 2 --out ${O}/limited-m.csv --marks ${O}/limited-marks.csv")
# a closed standard error does not turn the CSV into the messages' file
gyro_cli_test("output: with stderr closed the CSV stays valid" 0 "done" --csv ${O}/closed.csv 6
              -- sh -c "${GYRO} cardan --t-end 0.01 --out ${O}/closed.csv 2>&-
                        echo done 1>&2")
# rows reach the file at least once a second (a slow run: well under a block in 2.5 s)
gyro_cli_test("output: rows are flushed at least once a second" 0 "^flushed$"
              -- sh -c "rm -f ${O}/slow.csv
                        ${GYRO} cardan --Omega 1e5 --revolutions 100000 --dt-out 2 --out ${O}/slow.csv 2>/dev/null &
                        sleep 2.5
                        n=$(awk -F, 'NF == 6' ${O}/slow.csv 2>/dev/null | wc -l)
                        kill -INT $!
                        wait $!
                        [ $n -ge 2 ] && echo flushed 1>&2")

# the JSON summary
gyro_cli_test("output: the summary records the version and every option" 0
              "\"gyro_version\": \"${PROJECT_VERSION}\".*\"status\": \"completed\".*\"options\": \\{.*\"--beta0\": \"0.1\".*\"--t-end\": \"0.01\".*\"--rtol\": \"1e-10\".*\"--marks\": null"
              -- sh -c "${GYRO} cardan --t-end 0.01 --beta0 0.1 --out ${O}/js.csv --summary ${O}/js.json 2>/dev/null && tr -d '\\n' < ${O}/js.json 1>&2")
gyro_cli_test("output: a failed run leaves no previous summary" 0 "^removed$"
              -- sh -c "echo '{\"status\": \"completed\"}' > ${O}/stale.json
                        ${GYRO} cardan --max-steps 2000 --out ${O}/stale.csv --summary ${O}/stale.json 2>/dev/null
                        [ $? = 3 ] && [ ! -e ${O}/stale.json ] && echo removed 1>&2")
gyro_cli_test("output: the summary is written atomically (no temporary file left)" 0 "^clean$"
              -- sh -c "mkdir -p ${O}/atomic && rm -f ${O}/atomic/* ${O}/atomic/.s* && ${GYRO} fluid-top --out ${O}/atomic/f.csv --summary ${O}/atomic/s.json 2>/dev/null && [ \"$(ls -A ${O}/atomic | tr '\\n' ' ')\" = 'f.csv s.json ' ] && echo clean 1>&2")
# horizon's CSV, written through the same layer (its destructor's error reaches main's exit status)
gyro_cli_test("output: horizon --out /dev/full exits 4 naming the file" 4 "I/O error: writing '/dev/full' failed: No space left on device"
              -- ${GYRO} horizon --t-end 600 --out /dev/full)
# a slow run's first rows reach the file within a second or so, long before a block is full
gyro_cli_test("output: a slow run's rows reach the file within seconds" 0 "^flushed$"
              -- sh -c "rm -f ${O}/slower.csv
                        ${GYRO} cardan --Omega 1e5 --revolutions 100000 --dt-out 10 --out ${O}/slower.csv 2>/dev/null &
                        sleep 3.5
                        n=$(awk -F, 'NF == 6' ${O}/slower.csv 2>/dev/null | wc -l)
                        kill -INT $!
                        wait $!
                        [ $n -ge 2 ] && echo flushed 1>&2")
# the estimator's report is its result: a full standard output is an I/O error, not exit 0 (issue 14)
gyro_cli_test("output: horizon --estimate-delta to a full standard output exits 4" 4
              "I/O error: writing standard output failed: No space left on device"
              -- sh -c "${GYRO} horizon --latitude-deg 60 --delta 2e-4 --tilt0-arcmin 1 --t-end 172800 --out ${O}/est-full.csv 2>/dev/null && ${GYRO} horizon --estimate-delta ${O}/est-full.csv > /dev/full")
