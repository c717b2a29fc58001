"""Compile the simulation path ahead, in parts, on several processes at once.

A cold start compiles the integrator, the four continuous-time loops and the sampled-data
runner (about a minute of CPU). They share no compiled code, so processes that compile
different parts at once and write numba's on-disk cache split that cost; ``fwmav
reproduce`` and sweeps on processes do this before their runs, which then load the parts
from the cache.
"""
import numpy as np

from .closed_loop import dynamics
from .engine import radau
from .engine.common import RHS_SIGNATURE
from .scenarios.model import PAPER_SCENARIOS, REALISTIC_SCENARIOS, load_scenario
from .simulation import MAX_STEPS, absolute_tolerance, build_run, simulate
from .vehicle.model import load_vehicle


def _decay(t, x, p):
    return -x


PRECOMPILE_PARTS = ("engine", "loops", "sampled")


def precompile(part):
    """Compile (or load from numba's cache) one independent part of the simulation path.

    ``"engine"``: the Radau integrator (on a trivial right-hand side); ``"loops"``: the
    four continuous-time loops and their recorded signals; ``"sampled"``: the
    sampled-data runner with the controllers and the held plant. The parts share no
    compiled code, so processes that compile different parts at the same time and
    write numba's cache split the cold-start cost (``fwmav reproduce`` does this).
    """
    from numba import cfunc

    vehicle = load_vehicle("hummingbird-robot")
    if part == "engine":
        run = build_run(load_scenario(PAPER_SCENARIOS[0]), vehicle)
        decay = cfunc(RHS_SIGNATURE, cache=True)(_decay)
        x0 = np.zeros(run.x0.size)
        radau.integrate(decay, dynamics.guard, x0, run.t[:2], run.p, 1e-6,
                         absolute_tolerance(run, 1e-6), 0.0, np.inf, MAX_STEPS)
    elif part == "loops":
        for name in PAPER_SCENARIOS:
            run = build_run(load_scenario(name), vehicle)
            run.loop.rhs()(0.0, run.x0, run.p)
            dynamics.signals(run.loop.evaluate(), run.t[:1], run.x0[None, :], run.p)
    elif part == "sampled":
        simulate(REALISTIC_SCENARIOS[0], vehicle, duration=0.01)
    else:
        raise ValueError(f"unknown part {part!r}; expected one of {PRECOMPILE_PARTS}")


def precompile_parts(scenarios):
    """The parts of :func:`precompile` that runs of ``scenarios`` (Scenario objects) use."""
    sampled = [sc.sample_rate is not None for sc in scenarios]
    return (["engine", "loops"] if not all(sampled) else []) + (["sampled"] if any(sampled) else [])


def precompile_on(pool, parts):
    """Compile ``parts`` on the workers of a ``concurrent.futures`` pool at once, and wait.

    Does nothing for a single part: there is nothing to share out.
    """
    if len(parts) > 1:
        for future in [pool.submit(precompile, part) for part in parts]:
            future.result()
