#!/usr/bin/env bash
# expect.sh STATUS REGEX [--csv FILE COLUMNS] -- COMMAND...
# Runs COMMAND; passes when it exits with STATUS, its stderr matches REGEX (grep -E), and, with --csv,
# FILE is a valid CSV: a header and only whole rows of COLUMNS numeric fields; where the header ends with
# status,message (a grid's rows: cli/csv.hpp), those two are a status word and its message (text).
set -u
want=$1 regex=$2; shift 2
csv="" cols=0
if [ "$1" = "--csv" ]; then csv=$2 cols=$3; shift 3; fi
[ "$1" = "--" ] && shift
err=$(mktemp)
"$@" >/dev/null 2>"$err"
got=$?
status=0
if [ "$got" != "$want" ]; then echo "exit status $got, expected $want"; status=1; fi
if ! grep -Eq -- "$regex" "$err"; then echo "stderr does not match /$regex/:"; cat "$err"; status=1; fi
if [ -n "$csv" ]; then
  if ! awk -F, -v n="$cols" 'NR == 1 { if (NF != n) exit 1; text = $(NF - 1) == "status" && $NF == "message"; next }
       { if (text) {
           if (!match($0, /,(ok|bad_input|solver_failure|io_error|error),("([^"]|"")*"|[^,"]*)$/)) exit 1
           $0 = substr($0, 1, RSTART - 1)
           if (NF != n - 2) exit 1
         } else if (NF != n) exit 1
         for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$|^-?(inf|nan)$/) exit 1 }
       END { if (NR < 2) exit 1 }' "$csv"; then
    echo "$csv is not a valid CSV of $cols columns"; status=1
  fi
fi
rm -f "$err"
exit $status
