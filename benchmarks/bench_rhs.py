"""Cost of one evaluation of the compiled right-hand sides, and of whole runs.

Prints absolute numbers only (no baseline is kept; compare two runs of this script):

1. per evaluation, each of the four paper closed loops ``run.loop.rhs()`` and the held plant
   ``run.loop.held_rhs()`` of a realistic scenario (gusts, actuators), called from a compiled loop
   ``for i in range(n): s += f(t_i, x, p)[0]`` on a state near the initial one;
2. with ``--components``, the same for the main pieces of the right-hand side (references,
   disturbance, attitude and position dynamics, controllers, the plant);
3. the wall time of ``simulate("realistic-model-based")`` (sampled-data, 20 s) and of
   ``simulate("paper-model-based", duration=2.0)`` (continuous loop, Radau IIA engine).

Everything is called once before it is timed (numba loads or compiles it then); each time is the
best of ``--repeat`` runs. Times are CPU times of this process (``time.process_time``): on a shared
virtual machine the wall clock also counts the time the host gives the CPU to others (it varied by
a factor of 3 from run to run here), the CPU time does not. Whole runs also show the wall time.
Usage::

    python benchmarks/bench_rhs.py [--n 200000] [--repeat 5] [--components] [--skip-runs]
"""
import argparse
import time

import numpy as np
from numba import njit

from fwmav.closed_loop import dynamics
from fwmav.closed_loop.control import SIGNALS
from fwmav.closed_loop.dynamics import work_size
from fwmav.closed_loop.layout import (DQ, DQT, P_GRAVITY, P_HOLD, P_INERTIA, P_MASS, P_REFERENCE,
                                      PLANT_SIZE, Q, QT)
from fwmav.controllers.pd import pd_attitude
from fwmav.controllers.position import position_control
from fwmav.references import sinusoid
from fwmav.scenarios.model import PAPER_SCENARIOS, load_scenario
from fwmav.simulation import build_run, simulate
from fwmav.vehicle.attitude import attitude_acceleration
from fwmav.vehicle.model import load_vehicle
from fwmav.vehicle.position import position_acceleration

VEHICLE = "hummingbird-robot"
DT = 1e-6      # time increment between the evaluations of a loop


@njit
def _loop_rhs(f, x, p, n):
    s = 0.0
    for i in range(n):
        s += f(i * DT, x, p)[0]
    return s


@njit
def _loop_held(f, x, p, scratch, n):
    s, dx = 0.0, np.empty(x.size)
    for i in range(n):
        f(i * DT, x, p, dx, scratch)
        s += dx[0]
    return s


@njit
def _loop_sinusoid(table, n):
    s = 0.0
    for i in range(n):
        s += sinusoid(i * DT, table)[0][0]
    return s


@njit
def _loop_disturbance(p, n):
    s = 0.0
    for i in range(n):
        s += dynamics.disturbance_at(i * DT, p)[0]
    return s


@njit
def _loop_attitude(inertia, q, dq, torque, d, n):
    s = 0.0
    for i in range(n):
        s += attitude_acceleration(inertia, q, dq, torque, d)[0]
    return s


@njit
def _loop_position_dynamics(mass, gravity, q, force, d, n):
    s = 0.0
    for i in range(n):
        s += position_acceleration(mass, gravity, q, force, d)[0]
    return s


@njit
def _loop_pd(q, dq, qd, dqd, kp, kd, n):
    s = 0.0
    for i in range(n):
        s += pd_attitude(q, dq, qd, dqd, kp, kd)[0]
    return s


@njit
def _loop_position_control(x1, x2, x1d, dx1d, ddx1d, z, q, mass, gravity, k3, k4, kobs, w, n):
    s = 0.0
    for i in range(n):
        s += position_control(x1, x2, x1d, dx1d, ddx1d, z, q, mass, gravity, k3, k4, kobs,
                              w)[0][0]
    return s


@njit
def _loop_control(control, x, p, n):
    s = 0.0
    dx = np.zeros(x.size)
    sig = np.empty(SIGNALS)
    work = np.empty(dynamics.work_size(p))
    for i in range(n):
        control(i * DT, x, x, p, dx, sig, work)
        s += sig[0]
    return s


@njit
def _loop_plant(vehicle, x, u, p, n):
    s = 0.0
    dx = np.zeros(x.size)
    for i in range(n):
        s += vehicle(i * DT, x, u, p, dx)[0][0]
    return s


def per_call(loop, args, n, repeat):
    """Best CPU time of ``repeat`` runs of ``loop(*args, n)`` divided by ``n``, in µs."""
    loop(*args, 10)   # compile / load
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        loop(*args, n)
        best = min(best, time.process_time() - t0)
    return best / n * 1e6


def run_time(fn, repeat):
    """Best CPU and best wall time (s) of ``repeat`` calls of ``fn`` after a warm-up call."""
    fn()
    cpu = wall = np.inf
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        cpu = min(cpu, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - t0)
    return cpu, wall


def state_near_start(run, seed=0):
    rng = np.random.default_rng(seed)
    return run.x0 + rng.normal(scale=0.02, size=run.x0.size)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200_000, help="evaluations per timing loop")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--components", action="store_true", help="also time the pieces")
    ap.add_argument("--skip-runs", action="store_true", help="no whole simulations")
    args = ap.parse_args()
    vehicle = load_vehicle(VEHICLE)
    n, rep = args.n, args.repeat

    print(f"per evaluation (µs of CPU), vehicle {VEHICLE}, best of {rep} x {n}")
    for name in PAPER_SCENARIOS:
        run = build_run(load_scenario(name), vehicle)
        x = state_near_start(run)
        us = per_call(_loop_rhs, (run.loop.rhs(), x, run.p), n, rep)
        print(f"  RHS[{run.scenario.controller_name:18s}] {name:28s} {us:8.3f}")
    real = build_run(load_scenario("realistic-model-based"), vehicle)
    x = state_near_start(real)
    p_held = real.p.copy()
    u0, _ = real.loop.control_values(0.0, x, x, p_held, np.zeros(x.size))
    p_held[P_HOLD:P_HOLD + 6] = u0
    us = per_call(_loop_held, (real.loop.held_rhs(), x, p_held,
                               np.empty(SIGNALS + work_size(p_held))), n, rep)
    print(f"  rhs_held {'':12s} realistic-model-based        {us:8.3f}")

    if args.components:
        print("components (µs per call)")
        paper = build_run(load_scenario("paper-model-based"), vehicle)
        pp = paper.p
        xp = state_near_start(paper)
        mat = lambda p, o: p[o:o + 9].reshape(3, 3).copy()   # noqa: E731
        ref_table = pp[P_REFERENCE:P_REFERENCE + 24].reshape(4, 6).copy()
        ref, dref, ddref = sinusoid(0.3, ref_table)
        q, dq = xp[Q:Q + 3].copy(), xp[DQ:DQ + 3].copy()
        torque, d6 = np.full(3, 1e-3), np.full(6, 1e-4)
        rows = [
            ("references.sinusoid", _loop_sinusoid, (ref_table,)),
            ("disturbance_at (paper)", _loop_disturbance, (pp,)),
            ("disturbance_at (realistic, gusts)", _loop_disturbance, (real.p,)),
            ("attitude_acceleration", _loop_attitude,
             (mat(pp, P_INERTIA), q, dq, torque, d6[:3].copy())),
            ("position_acceleration", _loop_position_dynamics,
             (pp[P_MASS], pp[P_GRAVITY], q, torque, d6[3:].copy())),
            ("pd_attitude", _loop_pd,
             (q, dq, ref[:3].copy(), dref[:3].copy(), paper.scenario.attitude_gains["K1"],
              paper.scenario.attitude_gains["K2"])),
            ("position_control", _loop_position_control,
             (xp[QT:QT + 3].copy(), xp[DQT:DQT + 3].copy(), ref[3:].copy(), dref[3:].copy(),
              ddref[3:].copy(), xp[PLANT_SIZE:PLANT_SIZE + 3].copy(), q, pp[P_MASS],
              pp[P_GRAVITY], *(paper.scenario.position_gains[k]
                               for k in ("K3", "K4", "observer_gain", "e1_weight")))),
            ("plant (realistic)", _loop_plant, (real.loop.vehicle_values, x, u0, real.p)),
        ]
        for kind_name in PAPER_SCENARIOS:
            r = build_run(load_scenario(kind_name), vehicle)
            rows.append((f"control[{r.scenario.controller_name}]", _loop_control,
                         (r.loop.control(), state_near_start(r), r.p)))
        for label, loop, a in rows:
            print(f"  {label:36s} {per_call(loop, a, n, rep):8.3f}")

    if not args.skip_runs:
        print("whole runs (s), best of 3:                          CPU     wall")
        cpu, t = run_time(lambda: simulate("realistic-model-based", vehicle), 3)
        print(f"  simulate('realistic-model-based')              {cpu:8.3f} {t:8.3f}"
              f"   ({cpu / 20000 * 1e6:.1f} µs CPU per 1 ms sample)")
        cpu, t = run_time(lambda: simulate("paper-model-based", vehicle, duration=2.0), 3)
        print(f"  simulate('paper-model-based', duration=2.0)    {cpu:8.3f} {t:8.3f}")


if __name__ == "__main__":
    main()
