"""Time each paper scenario on the default vehicle against a plain NumPy + SciPy Radau reference.

For every scenario, in one run on one machine:

1. a tight solve with fwmav (rtol 1e-10) is the truth for the tracking errors;
2. the reference (NumPy right-hand side, ``solve_ivp(method="Radau")``, rtol 1e-6, atol 1e-9 — what
   most users would write) is timed and its attitude/position error against the truth measured;
3. fwmav is timed at the loosest rtol of a ladder whose error against the truth is no larger than the
   reference's (equal accuracy), and at the same rtol as the reference.

Each side is timed ``--repeat`` times, the two interleaved (reference, fwmav, reference, ...), and
the best of each is kept, so that a machine busy for a while slows both alike. Prints one line
per scenario with both times and their ratio. Usage::

    python benchmarks/bench_engine.py [--horizon 20] [--repeat 3] [--scenarios paper-pd ...]
"""
import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from quoted import beside  # noqa: E402
from reference_numpy import Reference  # noqa: E402

from fwmav.scenarios.model import PAPER_SCENARIOS, load_scenario  # noqa: E402
from fwmav.simulation import simulate  # noqa: E402
from fwmav.vehicle.model import load_vehicle  # noqa: E402

ERRORS = ("e_roll", "e_pitch", "e_yaw", "e_x", "e_y", "e_z")
LADDER = (1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9)


def error_matrix_from_states(ref, y):
    r = np.array([ref.ref(t)[0] for t in ref.run.t[: y.shape[1]]])
    pose = np.concatenate([y[0:3].T, y[6:9].T], axis=1)
    return pose - r


def deviation(a, b, t, t_from=5.0):
    """Max over t >= t_from (the second half of a shorter run) of |a − b| per loop."""
    w = t >= min(t_from, 0.5 * t[-1])
    d = np.abs(a[w] - b[w])
    return d[:, :3].max(), d[:, 3:].max()


def timed(call):
    t0 = time.perf_counter()
    call()
    return time.perf_counter() - t0


def errors(result):
    return np.column_stack([result[n] for n in ERRORS])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizon", type=float, default=20.0)
    ap.add_argument("--scenarios", nargs="*", default=list(PAPER_SCENARIOS))
    ap.add_argument("--vehicle", default="hummingbird-robot")
    ap.add_argument("--repeat", type=int, default=3, help="timings per side, best kept")
    args = ap.parse_args()
    vehicle = load_vehicle(args.vehicle)
    simulate(args.scenarios[0], vehicle, duration=0.05)   # load the compiled core once
    print(f"{'scenario':26s} {'ref s':>8s} {'ref err att/pos':>18s} {'fwmav rtol':>10s} "
          f"{'fwmav s':>8s} {'fwmav err att/pos':>18s} {'ratio':>7s} {'same-rtol s':>11s}")
    for name in args.scenarios:
        sc = replace(load_scenario(name), duration=args.horizon)
        truth = simulate(sc, vehicle, rtol=1e-10)
        t = truth.t
        t0 = time.perf_counter()
        ref_sol = Reference(sc, vehicle).solve(rtol=1e-6)
        t_ref = time.perf_counter() - t0
        ref = Reference(sc, vehicle)
        ref_err = deviation(error_matrix_from_states(ref, ref_sol.y), errors(truth), t)
        chosen = None
        for rtol in LADDER:
            t0 = time.perf_counter()
            r = simulate(sc, vehicle, rtol=rtol)
            elapsed = time.perf_counter() - t0
            err = deviation(errors(r), errors(truth), t)
            if err[0] <= ref_err[0] and err[1] <= ref_err[1]:
                chosen = (rtol, elapsed, err)
                break
        if chosen is None:
            print(f"{name:26s} {t_ref:8.2f} no fwmav tolerance in {LADDER} matched the reference")
            continue
        rtol, elapsed, err = chosen
        t_same = timed(lambda: simulate(sc, vehicle, rtol=1e-6))
        for _ in range(args.repeat - 1):             # interleaved: reference, fwmav, ...
            t_ref = min(t_ref, timed(lambda: Reference(sc, vehicle).solve(rtol=1e-6)))
            elapsed = min(elapsed, timed(lambda: simulate(sc, vehicle, rtol=rtol)))
            t_same = min(t_same, timed(lambda: simulate(sc, vehicle, rtol=1e-6)))
        print(beside(f"{name:26s} {t_ref:8.2f} {ref_err[0]:8.1e}/{ref_err[1]:8.1e} "
                     f"{rtol:10.0e} {elapsed:8.2f} {err[0]:8.1e}/{err[1]:8.1e} "
                     f"{t_ref / elapsed:7.1f} {t_same:11.2f}", "README.md", f"`{name}`",
                     "ratio"), flush=True)


if __name__ == "__main__":
    main()
