# The averaged Earth day with the instrument given explicitly (issue 14): the summary of `--scenario earth` records
# the instrument's effective values exactly (Q = 1.4000000000000001: (I0 + I1z + I2z)/I, not the 1.4 it rounds to),
# and typing those values reproduces the scenario's run byte for byte, with no fallback (the run is sensitive to an
# ulp of Q, docs/averaging.md: typed as 1.4 it fell back to direct integration, "too many steps" at t = 170 s).
if(NOT TARGET gyro_cli OR GYRO_SANITIZE)  # numerical: nothing for the sanitizers
  return()
endif()
file(WRITE ${OUT}/averaged_earth.sh [=[
#!/bin/sh
# averaged_earth.sh DIR GYRO
dir=$1 gyro=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
fail() { echo "FAIL: $*"; cat err 2>/dev/null; exit 1; }
run="cardan --driver averaged --t-end 86164 --max-steps 2000000"
"$gyro" $run --scenario earth --out scenario.csv --summary scenario.json 2>err || fail "the scenario run exited $?"
grep -q '"--Q": "1.4000000000000001"' scenario.json || fail "the summary does not record Q exactly: $(grep '"--Q"' scenario.json)"
args=""
for opt in P Q R S a phi omega Omega; do
  v=$(sed -n "s/^ *\"--$opt\": \"\(.*\)\",\{0,1\}$/\1/p" scenario.json)
  [ -n "$v" ] || fail "no --$opt in the summary's options"
  args="$args --$opt $v"
done
echo "explicit:$args"
"$gyro" $run $args --out explicit.csv 2>err || fail "the explicit run exited $?"
grep -Eq "fallback +none" err || fail "the explicit run fell back"
cmp scenario.csv explicit.csv || fail "the explicit run's CSV differs from the scenario's"
exit 0
]=])
add_test(NAME "cli: the averaged Earth day with the scenario's values typed explicitly is the scenario's run"
         COMMAND sh ${OUT}/averaged_earth.sh ${OUT}/avg-earth-explicit ${GYRO})
set_tests_properties("cli: the averaged Earth day with the scenario's values typed explicitly is the scenario's run"
                     PROPERTIES LABELS unit TIMEOUT 60)
