# The JSON summary's keys are machine keys (issue 14; include/gyro/summary_key.hpp): every top-level key of
# each subcommand's --summary is one snake_case word (letters, digits, '_'), none twice, each item's display label
# in "labels" under the same key; and the keys that name a quantity carry it plainly (included by cli_tests.cmake,
# which defines gyro_cli_test, GYRO and OUT).
if(NOT TARGET gyro_cli)
  return()
endif()
set(K ${OUT}/keys)
file(MAKE_DIRECTORY ${K})
file(WRITE ${K}/keys.sh [=[
#!/bin/sh
# keys.sh JSON: passes when the top-level keys are words, unique, and the same (less gyro_version, labels and
# options) as the keys of "labels"; prints the keys on stderr
awk '
  /^  "labels": \{/ { in_labels = 1; next }
  /^  "options": \{/ { in_options = 1; next }
  /^  \}/ { in_labels = in_options = 0; next }
  in_options { next }
  in_labels { if (match($0, /^    "[^"]*": /)) { k = substr($0, 6, RLENGTH - 8); label[k]++ } ; next }
  match($0, /^  "[^"]*": /) {
    k = substr($0, 4, RLENGTH - 6)
    if (k !~ /^[A-Za-z][A-Za-z0-9_]*$/) { print "not a machine key: " k; bad = 1 }
    if (seen[k]++) { print "twice: " k; bad = 1 }
    if (k != "gyro_version") item[k] = 1
    printf "%s ", k > "/dev/stderr"
  }
  END {
    for (k in item) if (!(k in label)) { print "no label for " k; bad = 1 }
    for (k in label) if (!(k in item)) { print "a label without an item: " k; bad = 1 }
    if (length(item) < 2) { print "no items"; bad = 1 }
    exit bad
  }' "$1"
]=])
set(KEYS "sh ${K}/keys.sh")
foreach(case "cardan;--t-end 0.01 --marks ${K}/m.csv" "cardan averaged;--driver averaged --Omega 1e4"
             "cardan curve;--curve kinematic --t-end 0.01" "gyrocompass;" "gyrocompass grid;--omega-range 0.9:1.1:3"
             "gyrocompass trajectory;--t-end 1" "fluid-top;" "horizon;--t-end 600")
  list(GET case 0 name)
  list(GET case 1 args)
  string(REPLACE " " "-" file ${name})
  string(REPLACE " " ";" sub ${name})
  list(GET sub 0 sub)
  gyro_cli_test("summary: ${name}'s JSON keys are machine keys, each with its label" 0 "^gyro_version model "
                -- sh -c "${GYRO} ${sub} ${args} --out ${K}/${file}.csv --summary ${K}/${file}.json 2>/dev/null && ${KEYS} ${K}/${file}.json")
endforeach()
# the keys a reader wants by name: the quantity and its unit, no formula (the printed labels keep theirs)
gyro_cli_test("summary: cardan's keys name mu, the return time and the final state with their units" 0
              "\"mu\": 0\\.00?[0-9].*\"t_end_s\": 0\\.01,.*\"return_time_T_s\": [0-9].*\"final_alpha_rad\": .*\"labels\": \\{.*\"mu\": \"mu = omega/Omega\""
              -- sh -c "${GYRO} cardan --t-end 0.01 --out ${K}/c.csv --summary ${K}/c.json 2>/dev/null && tr -d '\\n' < ${K}/c.json 1>&2")
gyro_cli_test("summary: gyrocompass's keys name the largest multiplier and the paper's criterion" 0
              "\"abs_lambda_max\": 1(\\.0*[0-9]*)?,.*\"criterion_41\": \"(un)?stable\".*\"labels\": \\{.*\"abs_lambda_max\": \"max \\|lambda\\|\""
              -- sh -c "${GYRO} gyrocompass --out ${K}/g.csv --summary ${K}/g.json 2>/dev/null && tr -d '\\n' < ${K}/g.json 1>&2")
gyro_cli_test("summary: the printed summary keeps its display labels" 0 "max \\|lambda\\| +1"
              -- ${GYRO} gyrocompass --out ${K}/g2.csv --summary ${K}/g2.json)
