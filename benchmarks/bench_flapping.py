"""Free flapping flight: fwmav's compiled plant against a NumPy + SciPy reference of the same plant.

The plant is ``flapping-hummingbird`` in free flight, torso and beating wings one multibody
system under the instantaneous air's wrench on the wings (docs/flapping-model.md), flying the
hover kinematics open loop from the offset of ``flapping-hover`` (1 cm, 0.05 rad). Both sides
fly the same wing: one whose chord is a known polynomial, so that the reference can integrate
the blade elements over span stations and move the body by Newton and Euler for each part
(:func:`fwmav.vehicle.flapping.reference.free_body_motion`, NumPy, vectorised over the
stations) while fwmav uses that wing's radius moments in closed form and its equations of
motion (M2) (one compiled call inside the composed loop's right-hand side).

In one run, on one machine:

1. the reference integrates its blade elements at the fewest span stations whose wrench is that
   of twice as many to 1e-7 (relative, over a wingbeat of a moving body): its own equal
   accuracy, not an over-resolved one;
2. the truth is an independent tight solve: the reference's plant at twice those stations,
   ``solve_ivp(method="DOP853")`` at rtol 1e-10 (nothing of fwmav's integrator or plant code);
3. the reference (``solve_ivp(method="RK45")``, rtol 1e-6, atol 1e-9, what most users would
   write for a non-stiff flapping body) is timed and its error against the truth measured over
   the whole trajectory (the largest angle and position errors at the end of every wingbeat,
   rad and m);
4. fwmav (its adaptive Dormand–Prince, the integrator of its sampled-data runs) is timed at the
   loosest rtol of a ladder whose error is no larger than the reference's (equal accuracy),
   the two sides timed in turn, best of ``--repeat``.

Prints both times and the ratio. Then, unless ``--no-processes``, it times whole processes with
numba's cache warm: ``fwmav simulate SCENARIO --duration 10 --no-figures`` for each flapping scenario (10 s of
controlled flight, 340 wingbeats, against a budget of 2 s for the prescribed kinematics),
beside the process that only imports numba and calls one cached function
(:data:`bench_startup.FLOOR`, the least any process using compiled code pays), and prints each
one's median and its ratio to that floor. Usage::

    python benchmarks/bench_flapping.py [--horizon 0.5] [--repeat 2] [--processes 5]
"""
import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_startup import FLOOR, wall  # noqa: E402
from reference_numpy import R_BI, T, Tdot  # noqa: E402

from fwmav.closed_loop.control import SIGNALS  # noqa: E402
from fwmav.closed_loop.dynamics import work_size  # noqa: E402
from fwmav.closed_loop.layout import P_HOLD, P_PLANT, P_WORK, PLANT_SIZE  # noqa: E402
from fwmav.components.base import views  # noqa: E402
from fwmav.engine.explicit import WORK_ROWS, dopri5_interval_work  # noqa: E402
from fwmav.scenarios.model import load_scenario  # noqa: E402
from fwmav.simulation import build_run  # noqa: E402
from fwmav.vehicle.flapping.layout import C_START, pack_geometry  # noqa: E402
from fwmav.vehicle.flapping.plant import FlappingWings, _wingbeat  # noqa: E402
from fwmav.vehicle.flapping.reference import free_body_motion, wing_moments  # noqa: E402
from fwmav.vehicle.model import load_vehicle  # noqa: E402

SCENARIOS = ("flapping-hover", "flapping-model-based", "flapping-nn-full-state",
             "flapping-nn-output-feedback", "flapping-motor-hover")
#: The budget is that of the prescribed kinematics; the motor-driven wings are timed beside.
BUDGETED = SCENARIOS[:4]
BUDGET = 2.0
LADDER = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8)


def chord(r, length=0.07):
    """A tapered wing of about the hummingbird's size (root 12 mm, tip 14 mm)."""
    x = r / length
    return 0.012 + 0.03 * x - 0.028 * x ** 2


def setup():
    """The run of ``flapping-hover`` with the polynomial wing, its hover command held."""
    vehicle = load_vehicle("flapping-hummingbird")
    table = vehicle.flapping
    table = table.model_copy(update={"wing": table.wing.model_copy(
        update=wing_moments(lambda r: chord(r, table.wing.length), table.wing.length))})
    run = build_run(load_scenario("flapping-hover"), vehicle)
    p = run.p.copy()
    p[P_HOLD:P_HOLD + 6] = [0, 0, 0, 0, 0, -vehicle.mass * vehicle.gravity]
    plant = views(FlappingWings, p, int(p[P_PLANT]), run.x0.copy(), run.x0.copy(),
                  np.empty(int(p[P_WORK])))
    plant["geometry"][:] = pack_geometry(table)
    return vehicle, table, run, p, plant


def fwmav_solve(run, p, times, rtol):
    """The plant states (len(times), 12) at ``times`` (from 0), one integration through them."""
    x = run.x0.copy()
    atol = run.atol * rtol
    stats = np.zeros(4, dtype=np.int64)
    work, scratch = np.empty((WORK_ROWS, x.size)), np.empty(SIGNALS + work_size(p))
    out, start, h = [], 0.0, 0.0
    for end in times:
        status, t, h = dopri5_interval_work(run.loop.held_rhs(), x, start, end, p, rtol, atol,
                                            h, 10_000_000, stats, work, scratch)
        assert status == 0 and t == end, (status, t)
        out.append(x[:PLANT_SIZE].copy())
        start = end
    return np.array(out)


def stations_for(ref_plant, tolerance=1e-7):
    """The fewest span stations whose body accelerations over a wingbeat of a moving body are
    those of twice as many to ``tolerance`` (relative to their largest), and that error."""
    t = np.linspace(0.0, 1.0 / ref_plant.f, 41)[:-1]
    nu, omega = np.array([0.3, -0.2, 0.1]), np.array([1.0, -2.0, 0.5])

    def motion(n):
        angular, linear = free_body_motion(t, ref_plant.cycle, nu, omega, [0.0, 0.0, 9.81],
                                           ref_plant.table, lambda r: chord(
                                               r, ref_plant.table.wing.length), n)
        return np.hstack([angular, linear])
    for n in (2, 3, 4, 5, 6, 8, 12, 16, 24, 32):
        a, b = motion(n), motion(2 * n)
        err = np.abs(a - b).max() / np.abs(b).max()
        if err <= tolerance:
            return n, err
    return 32, err


class ReferencePlant:
    """The same plant as plain NumPy: kinematics of the held command, span-station wrench,
    Newton and Euler for the torso and each part."""

    def __init__(self, vehicle, table, plant, u, stations=32):
        self.g, self.stations = vehicle.gravity, stations
        self.table, self.f = table, plant["rotation"][3]
        self.cycle = np.empty(plant["cycle"].size)
        _wingbeat(0.0, u, np.asarray(plant["rotation"]), np.asarray(plant["hover"]),
                  np.asarray(plant["inverse"]), np.asarray(plant["limits"]), self.cycle)

    def rhs(self, t, x):
        q, dq, v = x[0:3], x[3:6], x[9:12]
        tq, r_ib = T(q), R_BI(q).T
        omega = tq @ dq
        cycle = self.cycle.copy()
        cycle[C_START] = np.floor(t * self.f) / self.f
        angular, linear = free_body_motion(
            np.array([t]), cycle, r_ib.T @ v, omega, r_ib.T @ [0.0, 0.0, self.g], self.table,
            lambda r: chord(r, self.table.wing.length), self.stations)
        dx = np.empty(12)
        dx[0:3], dx[6:9] = dq, v
        dx[3:6] = np.linalg.solve(tq, angular[0] - Tdot(q, dq) @ dq)       # ω = T q̇ (1)
        dx[9:12] = r_ib @ linear[0]
        return dx


def error(x, truth):
    """The largest angle (rad) or position (m) error of states ``x`` (k, 12) against ``truth``."""
    return max(np.abs(x[:, 0:3] - truth[:, 0:3]).max(), np.abs(x[:, 6:9] - truth[:, 6:9]).max())


def whole_processes(repeat):
    """Median wall time of ``fwmav simulate SCENARIO --duration 10`` per scenario and of the
    numba floor process, interleaved, numba's cache warm (each is run once first)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONWARNINGS"] = "ignore"
    with tempfile.TemporaryDirectory() as tmp:
        floor = os.path.join(tmp, "numba_floor.py")
        with open(floor, "w") as f:
            f.write(FLOOR)
        commands = {name: [sys.executable, "-m", "fwmav.cli", "simulate", name, "--duration",
                           "10", "--no-figures", "--out", os.path.join(tmp, name)]
                    for name in SCENARIOS}
        commands["numba floor"] = [sys.executable, floor]
        for cmd in commands.values():
            wall(cmd, env)
        times = {name: [] for name in commands}
        for _ in range(repeat):
            for name, cmd in commands.items():
                times[name].append(wall(cmd, env))
    return {name: statistics.median(v) for name, v in times.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizon", type=float, default=0.5, help="s of flight (default 0.5)")
    ap.add_argument("--repeat", type=int, default=2, help="timings per side (best is kept)")
    ap.add_argument("--processes", type=int, default=5,
                    help="whole-process timings per scenario, median kept (default 5)")
    ap.add_argument("--no-processes", action="store_true", help="skip the whole processes")
    args = ap.parse_args(argv)
    vehicle, table, run, p, plant = setup()
    horizon, u = args.horizon, p[P_HOLD:P_HOLD + 6].copy()
    stations, wrench_error = stations_for(ReferencePlant(vehicle, table, plant, u))
    ref = ReferencePlant(vehicle, table, plant, u, stations)
    beats = np.arange(1, int(round(horizon * ref.f)) + 1) / ref.f
    times = beats[beats < horizon - 1e-12].tolist() + [horizon]
    tight = ReferencePlant(vehicle, table, plant, u, 2 * stations)
    t0 = time.perf_counter()
    truth = solve_ivp(tight.rhs, (0.0, horizon), run.x0[:PLANT_SIZE], method="DOP853",
                      rtol=1e-10, atol=1e-13, t_eval=times).y.T
    t_truth = time.perf_counter() - t0

    def reference():
        return solve_ivp(ref.rhs, (0.0, horizon), run.x0[:PLANT_SIZE], method="RK45",
                         rtol=1e-6, atol=1e-9, t_eval=times)
    sol = reference()
    ref_err, evals = error(sol.y.T, truth), sol.nfev
    for rtol in LADDER:
        if error(fwmav_solve(run, p, times, rtol), truth) <= ref_err:
            break
    best_ref = best = np.inf
    for _ in range(args.repeat):                    # the two sides in turn
        t0 = time.perf_counter()
        reference()
        best_ref = min(best_ref, time.perf_counter() - t0)
        t0 = time.perf_counter()
        x = fwmav_solve(run, p, times, rtol)
        best = min(best, time.perf_counter() - t0)
    print(f"free flapping flight, {horizon:g} s ({horizon * ref.f:.0f} wingbeats), hover "
          f"kinematics, best of {args.repeat}, errors at every wingbeat's end against the "
          f"reference's plant at {2 * stations} stations, DOP853 rtol 1e-10 ({t_truth:.0f} s):")
    print(f"  reference at {stations} span stations (its wrench that of {2 * stations} to "
          f"{wrench_error:.1e})")
    print(f"  NumPy + SciPy RK45 (rtol 1e-6)  {best_ref:8.3f} s   error {ref_err:.2e}   "
          f"({evals} wrench evaluations)")
    print(f"  fwmav (rtol {rtol:g})            {best:8.3f} s   error {error(x, truth):.2e}")
    print(f"  fwmav is faster by {best_ref / best:8.0f}x at equal accuracy")
    if args.no_processes:
        return
    medians = whole_processes(args.processes)
    floor = medians.pop("numba floor")
    print(f"whole processes, `fwmav simulate SCENARIO --duration 10` (340 wingbeats), numba's "
          f"cache warm, median of {args.processes} (budget {BUDGET:g} s):")
    for name, value in medians.items():
        verdict = ("within the budget" if value <= BUDGET else "OVER the budget") \
            if name in BUDGETED else "(motor-driven wings: no budget)"
        print(f"  {name:28s} {value:6.2f} s   {value / floor:4.2f}x numba's floor   {verdict}")
    print(f"  numba's floor (import, one cached function) {floor:.2f} s")


if __name__ == "__main__":
    main()
