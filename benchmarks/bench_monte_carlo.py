"""A 1000-run Monte Carlo of a realistic sampled-data scenario: the sweep against a plain loop.

The runs vary the controller's model of the vehicle (principal inertias ±20 % per axis,
mass ±10 %) and the sensor-noise seed of ``realistic-model-based`` (1 kHz controller,
20 s each). In one process, on this machine:

1. the sweep path (:func:`fwmav.sweep.runner.execute`, ``--jobs`` processes) runs all
   the runs and stores their rows;
2. the single-run path, ``fwmav.simulate`` in a plain Python loop, runs the first
   ``--loop-runs`` of the same runs; its time is scaled to all the runs;
3. optionally (``--cli-runs``) a shell-style loop of ``fwmav simulate`` processes, each
   given its run's parameters with ``--param``.

Prints the wall times and the ratios. Usage::

    python benchmarks/bench_monte_carlo.py [--runs 1000] [--loop-runs 100] [--jobs 2]
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from quoted import beside

from fwmav.scenarios.model import load_scenario
from fwmav.simulation import simulate
from fwmav.sweep.runner import execute, run_vehicle
from fwmav.sweep.spec import spec_from_dict
from fwmav.sweep.store import ResultStore


def monte_carlo(runs, scenario, duration):
    return spec_from_dict({
        "sweep": {"scenarios": [scenario], "mode": "random", "samples": runs, "seed": 0,
                  **({"duration": duration} if duration else {})},
        "parameters": {"model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3},
                       "model_error.mass_scale": {"uniform": [0.9, 1.1]},
                       "sensors.seed": {"integers": [0, 2 ** 31 - 1]}}})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--loop-runs", type=int, default=100)
    ap.add_argument("--cli-runs", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenario", default="realistic-model-based")
    ap.add_argument("--duration", type=float, default=None)
    args = ap.parse_args()
    spec = monte_carlo(args.runs, args.scenario, args.duration)
    runs = spec.runs()
    simulate(args.scenario, duration=0.05)          # load the compiled core in this process

    with tempfile.TemporaryDirectory() as tmp:
        store = ResultStore(tmp, spec.fingerprint(), len(runs))
        t0 = time.perf_counter()
        execute(runs, store, jobs=args.jobs, batch=max(1, args.runs // (20 * args.jobs)))
        t_sweep = time.perf_counter() - t0
        table = store.consolidate()
    failed = int((table["status"] != 0).sum())

    subset = runs[:args.loop_runs]
    t0 = time.perf_counter()
    for run in subset:
        simulate(load_scenario(run.scenario, run.scenario_overrides()), run_vehicle(run),
                 rtol=run.rtol, duration=run.duration)
    t_loop = (time.perf_counter() - t0) * len(runs) / len(subset)

    print(f"{args.runs} runs of {args.scenario} "
          f"({args.duration or load_scenario(args.scenario).duration:g} s each), "
          f"{failed} failed")
    print(beside(f"sweep, {args.jobs} processes:   {t_sweep:8.1f} s", "README.md",
                 "`fwmav sweep`, 2 processes", "wall time"))
    print(beside(f"plain loop of simulate():  {t_loop:8.1f} s "
                 f"(measured on {len(subset)} runs, scaled)   ratio {t_loop / t_sweep:5.2f}",
                 "README.md", "Python loop of `fwmav.simulate` (100 runs, scaled)",
                 "sweep is faster by"))
    if args.cli_runs:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            for i, run in enumerate(runs[:args.cli_runs]):
                params = [f"--param={name}={json.dumps(np.asarray(value).tolist())}"
                          for name, value in run.scenario_overrides().items()]
                subprocess.run([sys.executable, "-m", "fwmav.cli", "simulate", args.scenario,
                                "--out", str(Path(tmp) / str(i)), *params] +
                               (["--duration", str(args.duration)] if args.duration else []),
                               check=True, capture_output=True)
            t_cli = (time.perf_counter() - t0) * len(runs) / args.cli_runs
        print(f"shell loop of fwmav simulate: {t_cli:8.1f} s "
              f"(measured on {args.cli_runs} runs, scaled)   ratio {t_cli / t_sweep:5.2f}")


if __name__ == "__main__":
    main()
