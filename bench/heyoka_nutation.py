"""heyoka peer of bench/nutation_throughput.cpp: the Cardan gyro (1.1)-(1.2) with heyoka's Taylor integrator.

A co-process of the benchmark: it reads one command per line on stdin and answers one line on stdout, so the
C++ benchmark interleaves heyoka's runs with gyro's drivers in one invocation.

  init P Q R S a phi omega Omega alpha0 beta0     -> "ok <heyoka version>"  (or "unavailable <reason>")
  run TOL T_END                                   -> "x0 x1 x2 x3 steps seconds jit_seconds cpu_seconds"
  batch TOL T_END LANES                           -> the same for lane 0, seconds for all lanes together

The right-hand side is gyro's CardanGyro::rhs term for term, with the parameters as numbers (heyoka folds them
into its JIT-compiled code, its best case). taylor_adaptive with compact_mode=False (heyoka's fastest mode for
small systems); an integrator is JIT-compiled once per tolerance (jit_seconds: that compile, reported apart)
and reused; `seconds` is propagate_until alone (perf_counter), `cpu_seconds` the same in thread CPU time.
GYRO_HEYOKA_FACTORED=1 in the environment gives heyoka the same equations with their products factored by hand
the way gyro's Taylor generator factors its DAG (docs/taylor.md), to separate that pass from the integrators.
"""
import math
import os
import sys
import time


def main():
    try:
        import heyoka as hy
        import numpy as np
    except Exception as e:  # noqa: BLE001 - any import failure means "no peer"
        first = sys.stdin.readline()
        del first
        print(f"unavailable {type(e).__name__}: {e}".replace("\n", " "), flush=True)
        return
    cache = {}
    sys_eqs = None
    x0 = None
    for line in sys.stdin:
        cmd = line.split()
        if not cmd:
            continue
        if cmd[0] == "init":
            P, Q, R, S, a, phi, omega, Omega, alpha0, beta0 = map(float, cmd[1:])
            al, be, ad, bd = hy.make_vars("al", "be", "ad", "bd")
            cphi, sphi = math.cos(phi), math.sin(phi)
            kappa = a - sphi
            sa, ca, sb, cb = hy.sin(al), hy.cos(al), hy.sin(be), hy.cos(be)
            c = sphi * sb + cphi * ca * cb
            fb = Q - R * sb * sb
            dfb = -2 * R * sb * cb
            pp = (R - P) * cphi * ca - 2 * R * cb * c
            G = Omega * cb + omega * pp
            Fa = Omega * cphi * sa * cb + omega * (-R * c * cphi * sa * cb + S * cphi * cphi * sa * ca)
            Fb = Omega * (kappa * cb + cphi * ca * sb) + omega * R * c * (sphi * cb - cphi * ca * sb)
            sys_eqs = [
                (al, ad),
                (be, bd),
                (ad, -(dfb * ad * bd + G * bd + omega * Fa) / fb),
                (bd, (0.5 * dfb * ad * ad + G * ad - omega * Fb) / P),
            ]
            variant = ""
            if os.environ.get("GYRO_HEYOKA_FACTORED") == "1":
                # the same equations with the products factored by hand as gyro's generator factors its DAG
                # (docs/taylor.md): bd (G + f' ad) + ω Fa with ω Fa = sa (cb (ωΩ cφ − ω² R cφ c) + ω² S cφ² ca)
                sbcb_ad = sb * cb * ad
                wFa = sa * (cb * (omega * Omega * cphi - omega * omega * R * cphi * c) + omega * omega * S * cphi * cphi * ca)
                sys_eqs = [
                    (al, ad),
                    (be, bd),
                    (ad, -(bd * (G - 2 * R * sbcb_ad) + wFa) / fb),
                    (bd, (ad * (G - R * sbcb_ad) - omega * Fb) / P),
                ]
                variant = " (rhs factored by hand)"
            x0 = [alpha0, beta0, 0.0, 0.0]
            print(f"ok {hy.__version__}{variant}", flush=True)
        elif cmd[0] in ("run", "batch"):
            tol, t_end = float(cmd[1]), float(cmd[2])
            lanes = int(cmd[3]) if cmd[0] == "batch" else 0
            key = (tol, lanes)
            jit = 0.0
            if key not in cache:
                t0 = time.perf_counter()
                if lanes:
                    state = np.repeat(np.array(x0).reshape(4, 1), lanes, axis=1)
                    ta = hy.taylor_adaptive_batch(sys_eqs, state, tol=tol, compact_mode=False)
                else:
                    ta = hy.taylor_adaptive(sys_eqs, x0, tol=tol, compact_mode=False)
                jit = time.perf_counter() - t0
                cache[key] = ta
            ta = cache[key]
            if lanes:
                ta.set_time(np.zeros(lanes))
                ta.state[:] = np.repeat(np.array(x0).reshape(4, 1), lanes, axis=1)
                t0, c0 = time.perf_counter(), time.thread_time()
                ta.propagate_until(t_end)
                sec, cpu = time.perf_counter() - t0, time.thread_time() - c0
                steps = int(ta.propagate_res[0][3])
                x = ta.state[:, 0]
            else:
                ta.time = 0.0
                ta.state[:] = x0
                t0, c0 = time.perf_counter(), time.thread_time()
                res = ta.propagate_until(t_end)
                sec, cpu = time.perf_counter() - t0, time.thread_time() - c0
                steps = int(res[3])
                x = ta.state
            print(" ".join(repr(float(v)) for v in x), steps, repr(sec), repr(jit), repr(cpu), flush=True)
        elif cmd[0] == "quit":
            return


if __name__ == "__main__":
    main()
