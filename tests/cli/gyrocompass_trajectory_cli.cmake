# `gyro gyrocompass --t-end`: the trajectory mode (a valid CSV, the closed form at mu = 0, bad inputs named as
# typed). Included by cli_tests.cmake, which defines gyro_cli_test, GYRO, EXPECT and OUT.
if(NOT TARGET gyro_cli)
  return()
endif()
gyro_cli_test("gyrocompass trajectory: writes t,x1..x4 at every dt-out and t-end" 0 "rows written +101"
              --csv ${OUT}/gct1.csv 5 -- ${GYRO} gyrocompass --t-end 10 --dt-out 0.1 --out ${OUT}/gct1.csv)
gyro_cli_test("gyrocompass trajectory: the default output interval is t-end/1000" 0 "rows written +1001"
              --csv ${OUT}/gct2.csv 5 -- ${GYRO} gyrocompass --t-end 2 --x1-0 1 --out ${OUT}/gct2.csv)
gyro_cli_test("gyrocompass trajectory: runs from the physical options" 0 "status +completed"
              --csv ${OUT}/gct3.csv 5 -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 70
              --p 0.02 --t-end 480 --dt-out 10 --out ${OUT}/gct3.csv)
gyro_cli_test("gyrocompass trajectory: a grid option with --t-end is rejected as typed" 2
              "t-end: expected no grid option with a trajectory .*, got --omega-range 0.5:1:3"
              -- ${GYRO} gyrocompass --t-end 10 --omega-range 0.5:1:3 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: --series with --t-end is rejected" 2 "t-end: expected no grid option .*, got --series"
              -- ${GYRO} gyrocompass --t-end 10 --series --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: an initial state without --t-end is rejected by name" 2
              "x2-0: expected --t-end with it \\(it belongs to a trajectory\\), got no --t-end"
              -- ${GYRO} gyrocompass --x2-0 0.1 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: t-end <= 0 is rejected by name" 2 "t-end: expected a finite value > 0, got 0"
              -- ${GYRO} gyrocompass --t-end 0 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: dt-out <= 0 is rejected by name" 2 "dt-out: expected a finite value > 0, got -1"
              -- ${GYRO} gyrocompass --t-end 1 --dt-out -1 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: a NaN initial value is rejected by name" 2 "x3-0: expected a finite value, got nan"
              -- ${GYRO} gyrocompass --t-end 1 --x3-0 nan --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass trajectory: a negative atol is rejected by name" 2 "atol: expected a finite value >= 0, got -1"
              -- ${GYRO} gyrocompass --t-end 1 --atol -1 --out ${OUT}/x.csv)

# mu = 0: x' = A0 x is two uncoupled harmonic oscillators, (x1, x2) at nu and (x3, x4) at p:
#   x1 = x1_0 cos(nu t) + (g/nu) x2_0 sin(nu t),   x2 = x2_0 cos(nu t) - (nu/g) x1_0 sin(nu t),
#   x3 = x3_0 cos(p t) - (p/g) x4_0 sin(p t),      x4 = x4_0 cos(p t) + (g/p) x3_0 sin(p t).
# Every row is checked against them, each component relative to its oscillator's amplitude. Tolerance 1e-9:
# DOP853 at rtol 1e-12 over 60 s (3 periods of nu, 8 of p) errs by about 1e-11 of the amplitude (the global
# error grows about linearly with the periods); a wrong coefficient, sign or frequency errs by O(1). g = 2 so
# that g and 1/g cannot be confused.
file(WRITE ${OUT}/gyrocompass_closed_form.awk [=[
BEGIN { FS = ","; worst = 0 }
NR == 1 { next }
{
  t = $1; cn = cos(nu * t); sn = sin(nu * t); cp = cos(p * t); sp = sin(p * t)
  e[1] = x1 * cn + g / nu * x2 * sn; e[2] = x2 * cn - nu / g * x1 * sn
  e[3] = x3 * cp - p / g * x4 * sp;  e[4] = x4 * cp + g / p * x3 * sp
  a[1] = sqrt(x1 ^ 2 + (g / nu * x2) ^ 2); a[2] = sqrt(x2 ^ 2 + (nu / g * x1) ^ 2)
  a[3] = sqrt(x3 ^ 2 + (p / g * x4) ^ 2);  a[4] = sqrt(x4 ^ 2 + (g / p * x3) ^ 2)
  for (i = 1; i <= 4; i++) { d = $(i + 1) - e[i]; if (d < 0) d = -d; if (d / a[i] > worst) worst = d / a[i] }
  rows++
}
END {
  printf "closed form: %d rows, max relative error %.3g\n", rows, worst > "/dev/stderr"
  if (rows < 100 || worst > 1e-9) exit 1
}
]=])
gyro_cli_test("gyrocompass trajectory: mu = 0 follows the closed-form oscillators to 1e-9" 0
              "closed form: 121 rows, max relative error"
              -- sh -c "${GYRO} gyrocompass --mu 0 --g 2 --nu 0.3 --p 0.8 --x1-0 0.5 --x2-0 0.01 --x3-0 0.02 --x4-0 0.1 \
--t-end 60 --dt-out 0.5 --out ${OUT}/gct-mu0.csv 2>/dev/null && awk -v g=2 -v nu=0.3 -v p=0.8 -v x1=0.5 -v x2=0.01 \
-v x3=0.02 -v x4=0.1 -f ${OUT}/gyrocompass_closed_form.awk ${OUT}/gct-mu0.csv")
