#!/usr/bin/env bash
# sweep_bench.sh GYRO BARE_LOOP SPECDIR OUTDIR [MPIEXEC]: points per second of `gyro sweep` on 1 and 2 threads and
# (with MPIEXEC) 1 and 2 ranks, for the stability atlas and the Monte Carlo, side by side in one run; the parallel
# efficiency rate(2) / (2 rate(1)); and the sweep layer's overhead per point against the bare library loop
# (sweep_bare_loop) over the same points. Rates from the process's wall time (start and MPI launch included);
# the overhead from the in-process times (the sweep's "elapsed [s]", the loop's own clock).
set -eu
gyro=$1 bare=$2 specs=$3 out=$4 mpiexec=${5:-}
mkdir -p "$out" && cd "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
now() { date +%s.%N; }
calc() { awk "BEGIN { print $1 }"; }  # floating-point arithmetic (bc reads no 1e9)
elapsed() { sed -n 's/^  "elapsed_s": \(.*\),$/\1/p' "$1"; }
echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
printf '%-12s %-10s %8s %10s %12s %10s\n' study backend points wall_s points_per_s efficiency | tee sweep_bench.txt
for study in atlas monte_carlo; do
  spec=$specs/sweep_$study.toml
  declare -A rate=()
  for backend in threads1 threads2 mpi1 mpi2; do
    case $backend in
      threads*) cmd=("$gyro" sweep --threads "${backend#threads}") ;;
      mpi*) [ -n "$mpiexec" ] || continue; cmd=("$mpiexec" -n "${backend#mpi}" --oversubscribe "$gyro" sweep) ;;
    esac
    t0=$(now)
    "${cmd[@]}" --spec "$spec" --out "$study-$backend.csv" --summary "$study-$backend.json" 2>/dev/null
    t1=$(now)
    cmp "$study-threads1.csv" "$study-$backend.csv"  # every back end, the same bytes
    points=$(($(wc -l < "$study-$backend.csv") - 2))
    wall=$(calc "$t1 - $t0")
    rate[$backend]=$(calc "$points / $wall")
    eff=""
    [ "${backend: -1}" = 2 ] && eff=$(printf '%.2f' "$(calc "${rate[$backend]} / (2 * ${rate[${backend%2}1]})")")
    printf '%-12s %-10s %8d %10.3f %12.1f %10s\n' "$study" "$backend" "$points" "$wall" "${rate[$backend]}" "$eff" |
      tee -a sweep_bench.txt
  done
  # the sweep layer's overhead: gyro sweep --threads 1 in-process against the bare loop over the same points,
  # alternated 5 times, the minimum of each (the least disturbed by other work on the machine)
  sweep_s=1e9 bare_s=1e9
  for rep in 1 2 3 4 5; do
    "$gyro" sweep --threads 1 --spec "$spec" --out "$study-rep.csv" --summary "$study-rep.json" 2>/dev/null
    s=$(elapsed "$study-rep.json")
    case $study in
      atlas) read -r b n bad < <("$bare" atlas "$study-threads1.csv" 1.0 1.0) ;;
      monte_carlo) read -r b n bad < <("$bare" cardan "$study-threads1.csv" 1) ;;
    esac
    [ "$bad" = 0 ] || { echo "$study: $bad results of the bare loop differ from the sweep's"; exit 1; }
    sweep_s=$(calc "($s < $sweep_s) ? $s : $sweep_s")
    bare_s=$(calc "($b < $bare_s) ? $b : $bare_s")
  done
  printf '%-12s overhead: sweep %.3f s, bare loop %.3f s over %d points (min of 5): %.1f us a point, %.1f %% of a %.3f ms point\n' \
    "$study" "$sweep_s" "$bare_s" "$n" "$(calc "($sweep_s - $bare_s) / $n * 1e6")" \
    "$(calc "($sweep_s - $bare_s) / $bare_s * 100")" "$(calc "$bare_s / $n * 1e3")" |
    tee -a sweep_bench.txt
done
