"""fmu_step_invariance.py FMU: the Cardan FMU over 600 s in 600 communication steps of 1 s and in one step of
600 s ends in the same state to 1e-12. Without inputs the FMU never restarts its integrator at a communication
point: it steps on towards the stop time and reads each communication point from the dense output, so both
runs take the same integration steps and, the stop time being the same, end on the same numbers (in practice
bit for bit; 1e-12 is the tolerance the issue asks for). An FMU that restarted at each communication point
would take other steps and differ by the integration error (measured with a stop time at every communication
point: 1.3e-11; rtol 1e-10, 730 nutation cycles).
Parameters for which 600 s is a short run: Omega = 10 rad/s, omega = 0.01 rad/s (mu = 1e-3), released."""
import sys

from fmpy import simulate_fmu

fmu = sys.argv[1]
start = {"Omega": 10.0, "omega": 0.01, "push": 2}
outputs = ["alpha", "beta", "alpha_dot", "beta_dot"]
many = simulate_fmu(fmu, start_values=start, stop_time=600.0, output_interval=1.0, output=outputs)
one = simulate_fmu(fmu, start_values=start, stop_time=600.0, output_interval=600.0, output=outputs)
if len(many) != 601 or len(one) != 2:
    sys.exit(f"expected 601 and 2 rows, got {len(many)} and {len(one)}")
diff = max(abs(float(many[-1][c]) - float(one[-1][c])) for c in outputs)
moved = abs(float(many[-1]["alpha"]) - float(many[0]["alpha"]))
print(f"600 steps of 1 s vs 1 step of 600 s at t = {float(many[-1]['time'])}: max difference {diff:.3g} "
      f"(alpha moved {moved:.3g} rad)")
sys.exit(0 if diff <= 1e-12 and float(many[-1]["time"]) == 600.0 == float(one[-1]["time"]) else 1)
