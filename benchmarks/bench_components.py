"""Cost of a user's compiled controller against the equivalent built-in, per evaluation.

``examples/custom_controller/paper_pd.py`` is the paper's PD (81) written as a user's
component, in a file outside the package; ``paper-pd`` runs the built-in ``pd``. Both go
through the same composed loop (:mod:`fwmav.closed_loop.compose`). This times, in one run
and interleaved, per evaluation:

1. the whole right-hand side handed to the integrator (controllers, plant), and
2. the controllers alone (the sampled-data loop's call per sample),

from a compiled loop ``for i in range(n): f(t_i, x, p)`` on the same state, and prints the
ratio user / built-in (the target: at most 1.5). CPU time of this process, best of
``--repeat``. Usage::

    python benchmarks/bench_components.py [--n 200000] [--repeat 7]
"""
import argparse
import time
from pathlib import Path

import numpy as np
from bench_rhs import _loop_control, _loop_rhs  # the timing loops (this directory)

from fwmav.scenarios.model import load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.model import load_vehicle

ROOT = Path(__file__).resolve().parents[1]
USER = ROOT / "examples" / "custom_controller" / "paper-pd-user.toml"


def per_call(loop, f, run, x, n, repeat):
    loop(f, x, run.p, 10)                       # compiled (or loaded) before it is timed
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        loop(f, x, run.p, n)
        best = min(best, time.process_time() - t0)
    return best / n * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200_000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    vehicle = load_vehicle("hummingbird-robot")
    runs = {"built-in pd": build_run(load_scenario("paper-pd"), vehicle),
            "user paper_pd.py": build_run(load_scenario(USER), vehicle)}
    x = runs["built-in pd"].x0 + np.random.default_rng(0).normal(scale=0.02, size=15)
    times = {}
    for what, loop, get in (("right-hand side", _loop_rhs, lambda r: r.loop.rhs()),
                            ("controllers alone", _loop_control, lambda r: r.loop.control())):
        # interleaved: each repeat times both, so that drifts of the machine hit both
        t = {name: [] for name in runs}
        for _ in range(args.repeat):
            for name, run in runs.items():
                t[name].append(per_call(loop, get(run), run, x, args.n, 1))
        times[what] = {name: min(v) for name, v in t.items()}
    print(f"per evaluation (µs of CPU), best of {args.repeat} x {args.n}, hummingbird-robot")
    print(f"  {'':20s} {'built-in pd':>12s} {'user paper_pd.py':>17s} {'user / built-in':>16s}")
    for what, t in times.items():
        ratio = t["user paper_pd.py"] / t["built-in pd"]
        print(f"  {what:20s} {t['built-in pd']:12.3f} {t['user paper_pd.py']:17.3f} "
              f"{ratio:15.2f}x")


if __name__ == "__main__":
    main()
