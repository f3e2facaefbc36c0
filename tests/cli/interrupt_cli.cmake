# Interrupts (issue 14): every subcommand's long run stops on SIGINT, SIGTERM or SIGHUP within 5 s, exits 130,
# leaves a header and whole rows of the header's column count, and a summary whose status is "interrupted"
# (included by cli_tests.cmake, which defines gyro_cli_test, GYRO and OUT). The delays are fixed ("random
# moments" from a fixed seed) and the runs nominally far longer than them, so a loaded machine only moves the
# moment; the runs that produce rows fastest are read through a named pipe instead of a file.
if(NOT TARGET gyro_cli)
  return()
endif()
file(WRITE ${OUT}/interrupt.sh [=[
#!/bin/sh
# interrupt.sh SIGNAL DELAY COLUMNS CSV SUMMARY -- COMMAND...
# Starts COMMAND in the background, sends SIGNAL after DELAY seconds and passes when it exits 130 within 5 s
# of the signal, says "interrupted" on stderr, SUMMARY (a JSON file, or - for none) says "status":
# "interrupted", and CSV is a header of COLUMNS fields and whole rows of COLUMNS fields (ending in a line end).
# A CSV path ending in .fifo is made a named pipe read by awk as the run goes (runs too fast for a file).
sig=$1 delay=$2 cols=$3 csv=$4 summary=$5
shift 5
[ "$1" = "--" ] && shift
err=$(mktemp)
rm -f "$summary"
reader=""
case "$csv" in
  *.fifo)
    rm -f "$csv" "$csv.check"
    mkfifo "$csv" || exit 1
    awk -F, -v n="$cols" 'NF != n { bad++ } END { print NR, bad + 0 }' "$csv" > "$csv.check" &
    reader=$! ;;
  *) rm -f "$csv" ;;
esac
"$@" 2>"$err" &
pid=$!
sleep "$delay"
if ! kill -0 "$pid" 2>/dev/null; then echo "the run ended before the signal (make it longer)"; cat "$err"; exit 1; fi
kill -"$sig" "$pid"
i=0
while kill -0 "$pid" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
if kill -0 "$pid" 2>/dev/null; then
  kill -KILL "$pid"
  echo "still running 5 s after SIG$sig"
  exit 1
fi
wait "$pid"
got=$?
status=0
[ "$got" = 130 ] || { echo "exit status $got, expected 130"; status=1; }
grep -q "interrupted" "$err" || { echo "stderr does not say interrupted:"; cat "$err"; status=1; }
if [ "$summary" != - ]; then
  grep -q '"status": "interrupted"' "$summary" 2>/dev/null || { echo "$summary does not say interrupted"; status=1; }
fi
if [ -n "$reader" ]; then
  wait "$reader"
  read -r lines bad < "$csv.check"
  [ "$bad" = 0 ] && [ "$lines" -ge 1 ] || { echo "$csv: $lines lines, $bad not of $cols fields"; status=1; }
  echo "$lines lines"
else
  awk -F, -v n="$cols" 'NF != n { exit 1 } END { if (NR < 1) exit 1 }' "$csv" ||
    { echo "$csv: not a header and whole rows of $cols fields"; status=1; }
  [ "$(tail -c 1 "$csv" | od -An -c | tr -d ' ')" = '\n' ] || { echo "$csv does not end in a line end"; status=1; }
  echo "$(wc -l < "$csv") lines"
fi
rm -f "$err"
exit $status
]=])

function(gyro_interrupt_test name signal delay columns csv summary)
  add_test(NAME "cli: ${name}" COMMAND sh ${OUT}/interrupt.sh ${signal} ${delay} ${columns} ${csv} ${summary} -- ${ARGN})
  set_tests_properties("cli: ${name}" PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

gyro_interrupt_test("interrupt: cardan, a direct run, SIGINT" INT 0.8 6 ${OUT}/int-cardan.csv ${OUT}/int-cardan.json
                    ${GYRO} cardan --Omega 1e5 --revolutions 100000 --dt-out 1e-2 --out ${OUT}/int-cardan.csv
                    --summary ${OUT}/int-cardan.json)
gyro_interrupt_test("interrupt: cardan, SIGTERM" TERM 1.1 6 ${OUT}/int-term.csv ${OUT}/int-term.json
                    ${GYRO} cardan --Omega 1e5 --revolutions 100000 --dt-out 1e-2 --out ${OUT}/int-term.csv
                    --summary ${OUT}/int-term.json)
gyro_interrupt_test("interrupt: cardan, SIGHUP" HUP 0.9 6 ${OUT}/int-hup.csv ${OUT}/int-hup.json
                    ${GYRO} cardan --Omega 1e5 --revolutions 100000 --dt-out 1e-2 --out ${OUT}/int-hup.csv
                    --summary ${OUT}/int-hup.json)
gyro_interrupt_test("interrupt: cardan with --marks, a CVODE run" INT 1.2 6 ${OUT}/int-cvode.csv ${OUT}/int-cvode.json
                    ${GYRO} cardan --driver cvode-adams --push released --Omega 1e4 --revolutions 100000 --dt-out 1e-2
                    --out ${OUT}/int-cvode.csv --marks ${OUT}/int-cvode-marks.csv --summary ${OUT}/int-cvode.json)
# |beta0| a rounding short of pi/2: the steps stall between two outputs, and the run still stops (DOP853 polls
# the flag at every right-hand side)
gyro_interrupt_test("interrupt: cardan, a run stalled between outputs" INT 1.0 6 ${OUT}/int-stall.csv ${OUT}/int-stall.json
                    ${GYRO} cardan --beta0 1.5707963267948963 --out ${OUT}/int-stall.csv --summary ${OUT}/int-stall.json)
# ... with the SUNDIALS drivers too: the flag is polled in their right-hand side callbacks (the exception is
# parked on the compiled side and rethrown once CVODE/ARKODE returns)
gyro_interrupt_test("interrupt: cardan, a stalled CVODE BDF run" INT 1.0 6 ${OUT}/int-stall-bdf.csv ${OUT}/int-stall-bdf.json
                    ${GYRO} cardan --driver cvode-bdf --beta0 1.5707963267948963 --out ${OUT}/int-stall-bdf.csv
                    --summary ${OUT}/int-stall-bdf.json)
gyro_interrupt_test("interrupt: cardan, a stalled ARKODE run" TERM 1.0 6 ${OUT}/int-stall-ark.csv ${OUT}/int-stall-ark.json
                    ${GYRO} cardan --driver arkode-verner65 --beta0 1.5707963267948963 --out ${OUT}/int-stall-ark.csv
                    --summary ${OUT}/int-stall-ark.json)
# the issue's command: 100 sidereal days averaged (15 s uninterrupted)
gyro_interrupt_test("interrupt: cardan --driver averaged" INT 0.7 6 ${OUT}/int-avg.csv ${OUT}/int-avg.json
                    ${GYRO} cardan --scenario earth --driver averaged --t-end 8616400 --out ${OUT}/int-avg.csv
                    --summary ${OUT}/int-avg.json)
# ... and keeps the macro points found until then: rows stream as the driver finds them (cardan.cpp)
add_test(NAME "cli: interrupt: cardan --driver averaged keeps its rows so far"
         COMMAND sh -c "sh ${OUT}/interrupt.sh INT 1.5 6 ${OUT}/int-avg2.csv - -- ${GYRO} cardan --scenario earth \
--driver averaged --t-end 8616400 --out ${OUT}/int-avg2.csv && n=$(wc -l < ${OUT}/int-avg2.csv) && echo rows $n && \
[ $n -ge 3 ] && awk -F, 'NR > 2 && $1 <= t { exit 1 } { t = $1 }' ${OUT}/int-avg2.csv")
set_tests_properties("cli: interrupt: cardan --driver averaged keeps its rows so far" PROPERTIES LABELS unit TIMEOUT 60)
gyro_interrupt_test("interrupt: gyrocompass, a stability grid" INT 1.3 19 ${OUT}/int-grid.csv ${OUT}/int-grid.json
                    ${GYRO} gyrocompass --omega-range 0.25:1.8:2000 --mu-range 0:0.3:100 --threads 2
                    --out ${OUT}/int-grid.csv --summary ${OUT}/int-grid.json)
gyro_interrupt_test("interrupt: gyrocompass --resonances over a long grid" TERM 1.0 19 ${OUT}/int-res.csv ${OUT}/int-res.json
                    ${GYRO} gyrocompass --resonances --omega-range 0.1:3:200000 --threads 2
                    --out ${OUT}/int-res.csv --summary ${OUT}/int-res.json)
gyro_interrupt_test("interrupt: gyrocompass, a trajectory" HUP 0.9 5 ${OUT}/int-traj.csv ${OUT}/int-traj.json
                    ${GYRO} gyrocompass --t-end 1e9 --dt-out 10 --out ${OUT}/int-traj.csv --summary ${OUT}/int-traj.json)
gyro_interrupt_test("interrupt: fluid-top, a grid (validation pass)" INT 0.3 10 ${OUT}/int-fluid1.fifo ${OUT}/int-fluid1.json
                    ${GYRO} fluid-top --omega-range 1:2:50000000 --out ${OUT}/int-fluid1.fifo --summary ${OUT}/int-fluid1.json)
gyro_interrupt_test("interrupt: fluid-top, a grid (rows)" TERM 1.5 10 ${OUT}/int-fluid2.fifo ${OUT}/int-fluid2.json
                    ${GYRO} fluid-top --omega-range 1:2:5000000 --out ${OUT}/int-fluid2.fifo --summary ${OUT}/int-fluid2.json)
gyro_interrupt_test("interrupt: horizon, SIGHUP" HUP 1.0 12 ${OUT}/int-hz.csv ${OUT}/int-hz.json
                    ${GYRO} horizon --t-end 1e9 --dt-out 60 --out ${OUT}/int-hz.csv --summary ${OUT}/int-hz.json)
gyro_interrupt_test("interrupt: cardan --a 1e308 (stalled)" INT 0.9 6 ${OUT}/int-a.csv ${OUT}/int-a.json
                    ${GYRO} cardan --driver dop853 --a 1e308 --out ${OUT}/int-a.csv --summary ${OUT}/int-a.json)
gyro_interrupt_test("interrupt: cardan --omega 1e-300 (stalled)" TERM 1.0 6 ${OUT}/int-w.csv ${OUT}/int-w.json
                    ${GYRO} cardan --driver dop853 --omega 1e-300 --out ${OUT}/int-w.csv --summary ${OUT}/int-w.json)
# one Floquet point over a period of 6e300 s: its integration polls the flag at every right-hand side
gyro_interrupt_test("interrupt: gyrocompass, one point of an endless period" INT 0.8 19 ${OUT}/int-gw.csv ${OUT}/int-gw.json
                    ${GYRO} gyrocompass --omega 1e-300 --out ${OUT}/int-gw.csv --summary ${OUT}/int-gw.json)
# ... and with --marks: both files keep a header and whole rows only (the marks, sorted when the run completes,
# keep their header), and the summary says "interrupted"
add_test(NAME "cli: interrupt: cardan --driver averaged --marks keeps whole rows in both files"
         COMMAND sh -c "sh ${OUT}/interrupt.sh INT 0.7 6 ${OUT}/int-avgm.csv ${OUT}/int-avgm.json -- ${GYRO} cardan \
--scenario earth --driver averaged --t-end 8616400 --out ${OUT}/int-avgm.csv --marks ${OUT}/int-avgm-marks.csv \
--summary ${OUT}/int-avgm.json && [ \"$(head -1 ${OUT}/int-avgm-marks.csv)\" = t,alpha,beta,kind,F ] && \
awk -F, 'NF != 5 { exit 1 }' ${OUT}/int-avgm-marks.csv && [ \"$(tail -c 1 ${OUT}/int-avgm-marks.csv | od -An -c | tr -d ' ')\" = '\\n' ] \
&& echo marks whole")
set_tests_properties("cli: interrupt: cardan --driver averaged --marks keeps whole rows in both files" PROPERTIES
                     LABELS unit TIMEOUT 60)
# the estimator's reader polls the flag: an endless record (a pipe) stops on SIGINT with exit 130, not read forever
add_test(NAME "cli: interrupt: horizon --estimate-delta reading an endless record"
         COMMAND sh -c "rm -f ${OUT}/int-rec.fifo && mkfifo ${OUT}/int-rec.fifo || exit 1
(awk 'BEGIN { print \"t,azimuth_error\"; for (i = 0; ; i++) print i * 60 \",\" 1e-4 * sin(i * 0.07) }' > ${OUT}/int-rec.fifo 2>/dev/null &)
${GYRO} horizon --estimate-delta ${OUT}/int-rec.fifo --latitude-deg 60 > /dev/null 2> ${OUT}/int-rec.err &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
echo exit $rc
[ $rc = 130 ] && grep -q interrupted ${OUT}/int-rec.err")
set_tests_properties("cli: interrupt: horizon --estimate-delta reading an endless record" PROPERTIES LABELS unit TIMEOUT 30)
# a grid holds nothing per point: 5e7 fluid-top points (11 GB if held as they once were) run under a 1 GB
# address-space limit until the interrupt (not under AddressSanitizer, whose shadow memory alone needs far more
# address space than the limit)
if(NOT GYRO_SANITIZE)
add_test(NAME "cli: interrupt: fluid-top, 5e7 points under a 1 GB memory limit"
         COMMAND sh -c "ulimit -v 1000000 && exec sh ${OUT}/interrupt.sh INT 0.5 10 ${OUT}/int-fluid3.fifo ${OUT}/int-fluid3.json -- \
${GYRO} fluid-top --omega-range 1:2:50000000 --out ${OUT}/int-fluid3.fifo --summary ${OUT}/int-fluid3.json")
set_tests_properties("cli: interrupt: fluid-top, 5e7 points under a 1 GB memory limit" PROPERTIES LABELS unit TIMEOUT 60)
endif()
# a traced curve whose outputs are far apart (found by the CLI fuzz target: --t-end 4.66e96, so --dt-out
# defaults to 4.66e93 s) stops within a step of the signal
gyro_interrupt_test("interrupt: cardan --curve potential with outputs far apart" INT 0.5 3 ${OUT}/int-curve.csv ${OUT}/int-curve.json
                    ${GYRO} cardan --curve potential --t-end 4.66e96 --out ${OUT}/int-curve.csv --summary ${OUT}/int-curve.json)
