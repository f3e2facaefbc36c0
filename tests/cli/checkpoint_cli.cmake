# Checkpoint/resume (issue 14, cli/checkpoint.hpp): a run stopped at a fixed moment ("random" from a fixed seed)
# and resumed gives the same CSV bytes as an uninterrupted run, for the direct cardan run (taylor, dop853 with its
# marked points), the averaged one and horizon; a resume with other options, from a corrupt checkpoint or onto a
# cut CSV is refused (exit 2) naming the file (included by cli_tests.cmake, which defines GYRO and OUT).
if(NOT TARGET gyro_cli)
  return()
endif()
file(WRITE ${OUT}/checkpoint.sh [=[
#!/bin/sh
# checkpoint.sh DIR SIGNAL DELAY MARKS -- COMMAND...
# 1. COMMAND --out ref.csv (MARKS 1: --marks ref-marks.csv too): the uninterrupted run.
# 2. the same with --checkpoint run.ck --checkpoint-every 0.05, sent SIGNAL after DELAY s: INT must exit 130
#    saying "interrupted"; KILL (a crash) leaves the last periodic checkpoint and whatever rows were written.
# 3. --resume run.ck: exit 0, "resumed at t", and cmp: the CSVs are the uninterrupted run's, byte for byte.
# 4. refusals, exit 2 naming the checkpoint file: other options (--rtol 1e-9), a truncated checkpoint, a file that
#    is no checkpoint, none at all, a CSV cut shorter than the checkpoint recorded or changed within that part.
dir=$1 sig=$2 delay=$3 withmarks=$4
shift 4
[ "$1" = "--" ] && shift
rm -rf "$dir" && mkdir -p "$dir" || exit 1
cd "$dir" || exit 1
fail() { echo "FAIL: $*"; [ -f err ] && cat err; exit 1; }
outs() { if [ "$withmarks" = 1 ]; then echo "--out $1.csv --marks $1-marks.csv"; else echo "--out $1.csv"; fi; }
"$@" $(outs ref) 2>err || fail "the uninterrupted run exited $?"
"$@" $(outs run) --checkpoint run.ck --checkpoint-every 0.05 2>err &
pid=$!
sleep "$delay"
kill -0 "$pid" 2>/dev/null || fail "the run ended before the signal (make it longer)"
kill -"$sig" "$pid"
wait "$pid"
got=$?
if [ "$sig" = INT ]; then
  [ "$got" = 130 ] || fail "exit status $got after SIGINT, expected 130"
  grep -q interrupted err || fail "stderr does not say interrupted"
fi
[ -s run.ck ] || fail "no checkpoint written"
cmp -s run.csv ref.csv && fail "the stopped run's CSV is already complete (stop it earlier)"
"$@" $(outs run) --resume run.ck 2>err || fail "the resumed run exited $?"
grep -Eq "resumed at t \[s\] +[0-9]" err || fail "the summary does not say where it resumed"
grep -Eq "status +completed" err || fail "the resumed run did not complete"
cmp run.csv ref.csv || fail "the resumed CSV differs from the uninterrupted run's"
if [ "$withmarks" = 1 ]; then cmp run-marks.csv ref-marks.csv || fail "the resumed marks CSV differs"; fi
echo "resumed $(grep 'resumed at' err | tr -s ' '); $(wc -l < ref.csv) rows identical"
refused() {  # refused REGEX ARGS...: exit 2, the message names run.ck or the file and matches REGEX
  regex=$1
  shift
  "$@" 2>err >/dev/null
  got=$?
  [ "$got" = 2 ] || fail "exit status $got, expected 2: $*"
  grep -Eq -- "$regex" err || fail "the message does not match /$regex/"
}
refused "resume: .*'run.ck' \(other options: --rtol '[^']*' in the checkpoint, '1e-9' now" "$@" $(outs run) --resume run.ck --rtol 1e-9
head -c 200 run.ck > cut.ck
refused "resume: .*'cut.ck' \((truncated or corrupt|not a gyro checkpoint)" "$@" $(outs run) --resume cut.ck
printf 'hello' > junk.ck
refused "resume: .*'junk.ck' \(not a gyro checkpoint file" "$@" $(outs run) --resume junk.ck
refused "resume: .*'no-such.ck' \(cannot be read" "$@" $(outs run) --resume no-such.ck
head -c 10 ref.csv > run.csv
refused "resume: .*'run.ck' \('run.csv' is shorter \(10 bytes\) than at the checkpoint" "$@" $(outs run) --resume run.ck
[ "$(wc -c < run.csv)" = 10 ] || fail "a refused resume changed the CSV"
{ printf 'T'; tail -c +2 ref.csv; } > run.csv  # the header's first letter changed: the prefix differs
refused "resume: .*'run.ck' \('run.csv' differs in its first [0-9]+ bytes" "$@" $(outs run) --resume run.ck
exit 0
]=])

function(gyro_checkpoint_test name signal delay marks)
  string(MAKE_C_IDENTIFIER "${name}" dir)
  add_test(NAME "cli: checkpoint: ${name}" COMMAND sh ${OUT}/checkpoint.sh ${OUT}/ck-${dir} ${signal} ${delay} ${marks}
                                                     -- ${ARGN})
  set_tests_properties("cli: checkpoint: ${name}" PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

# the runs: about a second uninterrupted on one core (compute-bound: few rows), stopped after a quarter of it
# (ASan + UBSan at -O1 run it about 10 times slower: a tenth of the span there)
if(GYRO_SANITIZE)
  set(GYRO_CK_REVOLUTIONS 5)
else()
  set(GYRO_CK_REVOLUTIONS 50)
endif()
gyro_checkpoint_test("cardan taylor, SIGINT, resumed byte for byte" INT 0.25 0
                     ${GYRO} cardan --Omega 1e4 --revolutions ${GYRO_CK_REVOLUTIONS} --dt-out 0.05)
# the sanitizer build runs one of them (every cli: test gets its label, tests/CMakeLists.txt): the file's reading and
# writing, the refusals included, are the same code for all, and each run costs seconds there
if(NOT GYRO_SANITIZE)
  # a crash: the last periodic checkpoint (no interrupt) resumes as well
  gyro_checkpoint_test("cardan dop853 with --marks, SIGKILL, resumed from a periodic checkpoint" KILL 0.25 1
                       ${GYRO} cardan --driver dop853 --push released --Omega 1e4 --revolutions 6 --dt-out 0.05)
  gyro_checkpoint_test("cardan --driver averaged with --marks, SIGINT, resumed byte for byte" INT 0.25 1
                       ${GYRO} cardan --scenario earth --driver averaged --t-end 1000000)
  gyro_checkpoint_test("horizon, SIGINT, resumed byte for byte" INT 0.25 0
                       ${GYRO} horizon --t-end 1.2e8 --dt-out 3600)
endif()

gyro_cli_test("checkpoint: a SUNDIALS driver is refused with --checkpoint" 2
              "driver: expected taylor, dop853 or averaged with --checkpoint or --resume .*got 'cvode-adams'"
              -- ${GYRO} cardan --driver cvode-adams --checkpoint ${OUT}/x.ck --out ${OUT}/x.csv)
gyro_cli_test("checkpoint: --checkpoint needs a CSV file, not standard output" 2
              "out: expected a file with --checkpoint .*got '-'" -- ${GYRO} cardan --checkpoint ${OUT}/x.ck)
gyro_cli_test("checkpoint: --checkpoint-every must be positive" 2 "checkpoint-every: expected a finite value > 0, got 0"
              -- ${GYRO} cardan --checkpoint ${OUT}/x.ck --checkpoint-every 0 --out ${OUT}/x.csv)
gyro_cli_test("checkpoint: the paper's macro step has no checkpoints" 2 "macro: expected adaptive with checkpoints"
              -- ${GYRO} cardan --driver averaged --macro paper --checkpoint ${OUT}/x.ck --out ${OUT}/x.csv)
gyro_cli_test("checkpoint: horizon refuses NMEA output with --checkpoint" 2 "nmea: expected no NMEA output with --checkpoint"
              -- ${GYRO} horizon --nmea ${OUT}/x.nmea --checkpoint ${OUT}/x.ck --out ${OUT}/x.csv)

# another gyro version: the checkpoint's version field rewritten (its checksum made to match again), so the refusal
# is the version's, not the checksum's
file(WRITE ${OUT}/checkpoint_version.py [=[
import struct, sys
src, dst = sys.argv[1], sys.argv[2]
b = bytearray(open(src, "rb").read())
n = struct.unpack_from("<Q", b, 12)[0]  # after the magic (8) and the format (4): the version's length, then it
b[20:20 + n] = b"9" * n
h = 14695981039346656037
for c in b[:-8]:
    h = ((h ^ c) * 1099511628211) % (1 << 64)
struct.pack_into("<Q", b, len(b) - 8, h)
open(dst, "wb").write(bytes(b))
]=])
set(GYRO_CK_DIR ${OUT}/ck-version)
set(GYRO_CK_HZ "${GYRO} horizon --t-end 1e5 --dt-out 600 --out ${GYRO_CK_DIR}/v.csv")
add_test(NAME "cli: checkpoint: a checkpoint of another gyro version is refused, naming both versions"
         COMMAND sh -c "rm -rf ${GYRO_CK_DIR} && mkdir -p ${GYRO_CK_DIR} && \
${GYRO_CK_HZ} --checkpoint ${GYRO_CK_DIR}/v.ck --checkpoint-every 1e-9 2>/dev/null && \
${CMAKE_CURRENT_SOURCE_DIR}/fmu/venv_python.sh ${PROJECT_SOURCE_DIR}/.venv/bin/python ${OUT}/checkpoint_version.py \
${GYRO_CK_DIR}/v.ck ${GYRO_CK_DIR}/other.ck && \
${EXPECT} 2 \"resume: .*'${GYRO_CK_DIR}/other.ck' \\(written by gyro 9+, this is gyro ${PROJECT_VERSION}\\)\" -- \
${GYRO_CK_HZ} --resume ${GYRO_CK_DIR}/other.ck")
set_tests_properties("cli: checkpoint: a checkpoint of another gyro version is refused, naming both versions"
                     PROPERTIES LABELS unit TIMEOUT 60)
