#!/usr/bin/env bash
# sweep_test.sh MODE GYRO OUTDIR SPECDIR [MPIEXEC]: the acceptance checks of `gyro sweep` (tests/cli/sweep_cli.cmake).
#   same-bytes    a spec through --threads 1, --threads 2, two shards merged and (with MPIEXEC) mpirun -n 2: one CSV
#   single-run    every kept result of a sampled row is the single run's (same text: both print max_digits10)
#   resume        SIGINT part-way (threads, or MPI with MPIEXEC), then --resume: the bytes of an uninterrupted run
#                 (RESUME_SPEC: the spec, default cardan_slow; RESUME_AFTER: seconds before the SIGINT, default 0.3)
#   laws          the Monte Carlo draws follow their laws: sample means and standard deviations of n = 4000 draws
#                 within 5 standard errors of the law's (a fixed seed: a pass is deterministic; 5 sigma would fail a
#                 correct generator with probability < 1e-6 per moment), every draw inside its support
set -u
mode=$1 gyro=$2 out=$3 specs=$4 mpiexec=${5:-}
mkdir -p "$out" && cd "$out" || exit 1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
fail() { echo "FAIL: $*"; exit 1; }
sweep() { "$gyro" sweep "$@" 2>/dev/null; }
mpi() { "$mpiexec" -n 2 --oversubscribe "$gyro" sweep "$@" 2>/dev/null; }

case $mode in
same-bytes)
  for s in atlas cardan_mc; do
    rm -f "$s"-*.csv
    sweep --spec "$specs/$s.toml" --out "$s-t1.csv" --threads 1 || fail "$s: --threads 1"
    sweep --spec "$specs/$s.toml" --out "$s-t2.csv" --threads 2 || fail "$s: --threads 2"
    sweep --spec "$specs/$s.toml" --out "$s-p2.csv" --shard 2/2 || fail "$s: --shard 2/2"
    SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=2 sweep --spec "$specs/$s.toml" --out "$s-p1.csv" ||
      fail "$s: shard 1/2 from SLURM_ARRAY_TASK_ID"
    "$gyro" sweep merge "$s-p2.csv" "$s-p1.csv" --out "$s-merged.csv" 2>/dev/null || fail "$s: merge"
    cmp "$s-t1.csv" "$s-t2.csv" || fail "$s: --threads 2 differs from --threads 1"
    cmp "$s-t1.csv" "$s-merged.csv" || fail "$s: the merged shards differ from --threads 1"
    if [ -n "$mpiexec" ]; then
      mpi --spec "$specs/$s.toml" --out "$s-mpi.csv" || fail "$s: mpirun -n 2"
      cmp "$s-t1.csv" "$s-mpi.csv" || fail "$s: mpirun -n 2 differs from --threads 1"
    fi
    rows=$(($(wc -l < "$s-t1.csv") - 2))
    want=$(sed -n '1s/.* \([0-9]*\) points$/\1/p' "$s-t1.csv")
    [ "$rows" = "$want" ] || fail "$s: $rows rows for $want points"
    ! grep -qv ',ok,$' <(tail -n +3 "$s-t1.csv") || fail "$s: a point failed"
  done
  echo "same bytes: threads 1, threads 2, shards merged${mpiexec:+, mpirun -n 2}" ;;
single-run)
  sweep --spec "$specs/atlas.toml" --out atlas.csv || fail "atlas sweep"
  # every 50th row, and the last: index,omega,mu,abs_lambda_max,stable,status,message
  n=0
  while IFS=, read -r i omega mu lam stable status msg; do
    "$gyro" gyrocompass --g 1.0 --nu 1.0 --p 0.02 --omega "$omega" --mu "$mu" --out single.csv 2>/dev/null || fail "single run $i"
    got=$(awk -F, 'NR == 1 { for (c = 1; c <= NF; c++) col[$c] = c } NR == 2 { print $col["abs_lambda_max"] "," $col["stable"] }' single.csv)
    [ "$got" = "$lam,$stable" ] || fail "row $i: the sweep kept $lam,$stable, the single run gives $got"
    n=$((n + 1))
  done < <(awk -F, 'NR > 2 && ((NR - 3) % 50 == 0 || NR == 1250)' atlas.csv)
  sweep --spec "$specs/cardan_mc.toml" --out mc.csv || fail "cardan sweep"
  # every 4th row: index,beta0,a,final_alpha_rad,final_beta_rad,return_time_T_s,status,message
  while IFS=, read -r i beta0 a alpha beta T status msg; do
    "$gyro" cardan --t-end 0.2 --beta0 "$beta0" --a "$a" --out /dev/null --summary single.json 2>/dev/null || fail "cardan $i"
    for pair in "final_alpha_rad:$alpha" "final_beta_rad:$beta" "return_time_T_s:$T"; do
      key=${pair%%:*} want=${pair##*:}
      got=$(sed -n "s/^  \"$key\": \\(.*\\),\$/\\1/p" single.json)
      [ "$got" = "$want" ] || fail "cardan row $i: $key is $want in the sweep, $got in the single run"
    done
    n=$((n + 1))
  done < <(awk -F, 'NR > 2 && (NR - 3) % 4 == 0' mc.csv)
  echo "$n rows equal their single runs" ;;
resume)
  tag=threads run=sweep spec=${RESUME_SPEC:-cardan_slow}
  [ -n "$mpiexec" ] && tag=mpi run=mpi
  rm -f "resume-$tag"*.csv
  sweep --spec "$specs/$spec.toml" --out "resume-$tag-ref.csv" --threads 2 || fail "reference run"
  timeout -s INT "${RESUME_AFTER:-0.3}" bash -c "$(declare -f sweep mpi); gyro='$gyro' mpiexec='$mpiexec'; $run --spec '$specs/$spec.toml' --out 'resume-$tag.csv'"
  [ -s "resume-$tag.csv" ] || fail "no output after the interrupt"
  done_rows=$(($(wc -l < "resume-$tag.csv") - 2))
  points=$(sed -n '1s/.* \([0-9]*\) points$/\1/p' "resume-$tag-ref.csv")
  [ "$done_rows" -lt "$points" ] || fail "the interrupt came after the last point ($done_rows rows): nothing to resume"
  $run --spec "$specs/$spec.toml" --out "resume-$tag.csv" --resume || fail "--resume"
  cmp "resume-$tag-ref.csv" "resume-$tag.csv" || fail "the resumed output differs from an uninterrupted run"
  echo "resumed after $done_rows of $points rows: the same bytes" ;;
laws)
  sweep --spec "$specs/draws.toml" --out draws.csv || fail "draws sweep"
  # index,omega,mu,R,...: omega ~ N(3, 0.5), mu ~ U(0, 1), ln R ~ U(ln 0.1, ln 10)
  awk -F, 'NR > 2 {
      n++; o += $2; oo += $2 * $2; m += $3; mm += $3 * $3; l = log($4); r += l; rr += l * l
      if ($3 <= 0 || $3 >= 1 || $4 <= 0.1 || $4 >= 10) bad = bad " row " NR
    }
    function check(name, mean, sd, want_mean, want_sd,   se_mean, se_sd) {
      se_mean = want_sd / sqrt(n); se_sd = want_sd / sqrt(2 * n)  # sd of a mean; of an sd (normal; close for uniform)
      if ((mean - want_mean) ^ 2 > (5 * se_mean) ^ 2) { print name ": mean " mean ", law " want_mean; err = 1 }
      if ((sd - want_sd) ^ 2 > (5 * se_sd) ^ 2) { print name ": sd " sd ", law " want_sd; err = 1 }
    }
    END {
      if (n != 4000) { print n " draws"; exit 1 }
      if (bad != "") { print "outside the support:" bad; exit 1 }
      check("normal", o / n, sqrt(oo / n - (o / n) ^ 2), 3, 0.5)
      check("uniform", m / n, sqrt(mm / n - (m / n) ^ 2), 0.5, sqrt(1 / 12))
      w = log(10) - log(0.1)
      check("log-uniform (ln)", r / n, sqrt(rr / n - (r / n) ^ 2), 0, w / sqrt(12))
      exit err
    }' draws.csv || fail "a law's moments"
  echo "4000 draws of normal, uniform and log-uniform: moments within 5 standard errors" ;;
*) fail "unknown mode $mode" ;;
esac
