"""Whole-process cost of one run: ``fwmav simulate`` against a plain NumPy + SciPy reference process.

A user who runs one scenario pays for the whole process: interpreter start, imports, loading the
compiled core from numba's cache, reading the files, the stability check, the solve and writing the
outputs. This benchmark times, in one run on one machine and interleaved, the wall time of

1. ``fwmav simulate SCENARIO --rtol RTOL --no-figures --out DIR`` (a new process each time, numba's cache warm);
2. the reference process (``benchmarks/reference_numpy.py``): the same closed loop as a NumPy
   right-hand side integrated by ``scipy.integrate.solve_ivp(method="Radau")`` at the same rtol,
   writing its states as CSV. It imports only NumPy and SciPy; the run's arrays are prepared
   beforehand, so it pays nothing for fwmav's loaders.

and, for scale, a process that only imports numba and calls one function from numba's cache (the
least any process using numba's compiled code pays; it ends, as ``fwmav`` does, with its objects
frozen, :func:`gc.freeze`, so that the interpreter's final collections skip numba's). It
prints the median of each and the ratio.
Both run with Python's bytecode cache allowed, as on a user's machine (``PYTHONDONTWRITEBYTECODE``
is removed from their environment).
Usage::

    python benchmarks/bench_startup.py [--scenario paper-model-based] [--rtol 1e-6] [--repeat 5]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from reference_numpy import Reference  # noqa: E402


FLOOR = """import gc

from numba import njit


@njit(cache=True)
def one(x):
    return x + 1.0


one(1.0)
gc.freeze()     # as fwmav's command line does: no final collection over numba's objects
"""


def wall(cmd, env=None):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper-model-based")
    ap.add_argument("--vehicle", default="hummingbird-robot")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    from fwmav.scenarios.model import load_scenario
    from fwmav.vehicle.model import load_vehicle
    with tempfile.TemporaryDirectory() as tmp:
        arrays = Path(tmp) / "run.npz"
        np.savez(arrays, **Reference(load_scenario(args.scenario),
                                     load_vehicle(args.vehicle)).to_arrays())
        fwmav_cmd = [sys.executable, "-m", "fwmav.cli", "simulate", args.scenario, "--vehicle",
                     args.vehicle, "--rtol", str(args.rtol), "--no-figures",   # as the
                     "--out", str(Path(tmp) / "fwmav")]             # reference draws none
        ref_cmd = [sys.executable, str(HERE / "reference_numpy.py"), str(arrays),
                   str(Path(tmp) / "reference.csv"), str(args.rtol)]
        floor = Path(tmp) / "numba_floor.py"
        floor.write_text(FLOOR)
        floor_cmd = [sys.executable, str(floor)]
        # As on a user's machine, Python may cache the bytecode of fwmav's own modules (the
        # installed packages the reference imports have theirs already).
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONWARNINGS"] = "ignore"
        wall(fwmav_cmd, env)            # numba's cache is warm from here on
        wall(floor_cmd, env)
        times = {"fwmav": [], "reference": [], "floor": []}
        for _ in range(args.repeat):
            times["fwmav"].append(wall(fwmav_cmd, env))
            times["reference"].append(wall(ref_cmd, env))
            times["floor"].append(wall(floor_cmd, env))
    f, r, n = (statistics.median(times[k]) for k in ("fwmav", "reference", "floor"))
    print(f"{args.scenario} on {args.vehicle}, rtol {args.rtol:g}, whole processes, median of "
          f"{args.repeat}:")
    print(f"  fwmav simulate        {f:6.2f} s   (all: {', '.join(f'{x:.2f}' for x in times['fwmav'])})")
    print(f"  NumPy + SciPy Radau   {r:6.2f} s   (all: {', '.join(f'{x:.2f}' for x in times['reference'])})")
    print(f"  fwmav is faster by    {r / f:6.1f}x")
    print(f"  for scale: numba's own start-up (import, one cached function) {n:.2f} s; "
          f"at 5x fwmav would have {r / 5 - n:.2f} s for everything else")


if __name__ == "__main__":
    main()
