"""Compile the simulation path ahead, in parts, on several processes at once.

A cold start compiles the integrator, the continuous-time loops of the runs and the
sampled-data runner (about a minute of CPU for the paper's four loops). They share little
compiled code, so processes that compile different parts at once and write numba's on-disk
cache split that cost; ``fwmav reproduce`` and sweeps on processes do this before their runs,
which then load the parts from the cache.
"""
import numpy as np

from .closed_loop import dynamics
from .closed_loop.compose import compose
from .engine import radau
from .engine.common import RHS_SIGNATURE
from .scenarios.model import PAPER_SCENARIOS, REALISTIC_SCENARIOS, load_scenario
from .simulation import MAX_STEPS, absolute_tolerance, build_run, simulate
from .vehicle.model import load_vehicle


def _decay(t, x, p):
    return -x


def _nothing(t, x, p, dx, sig, work):
    pass


PRECOMPILE_PARTS = ("engine", "loop", "sampled")


def precompile(part):
    """Compile (or load from numba's cache) one independent part of the simulation path.

    ``"engine"``: the Radau integrator (on a trivial right-hand side) and the signal
    recorder; ``("loop", components)``: the continuous-time loop of these components
    (``Scenario.components``, :func:`fwmav.closed_loop.compose.compose`); ``"sampled"``:
    the sampled-data runner with the controllers and the held plant. The parts share little
    compiled code, so processes that compile different parts at the same time and write
    numba's cache split the cold-start cost (``fwmav reproduce`` does this).
    """
    from numba import cfunc

    kind = part if isinstance(part, str) else part[0]
    vehicle = load_vehicle("hummingbird-robot")
    if kind == "engine":
        run = build_run(load_scenario(PAPER_SCENARIOS[0]), vehicle)
        decay = cfunc(RHS_SIGNATURE, cache=True)(_decay)
        x0 = np.zeros(run.x0.size)
        radau.integrate(decay, dynamics.guard, x0, run.t[:2], run.p, 1e-6,
                         absolute_tolerance(run, 1e-6), 0.0, np.inf, MAX_STEPS)
        dynamics.signals(cfunc(dynamics.EVALUATE_SIGNATURE, cache=True)(_nothing), run.t[:1],
                         run.x0[None, :], run.p)
    elif kind == "loop":
        loop = compose(*part[1])
        loop.rhs()
        loop.evaluate()
    elif kind == "sampled":
        simulate(REALISTIC_SCENARIOS[0], vehicle, duration=0.01)
    else:
        raise ValueError(f"unknown part {part!r}; expected one of {PRECOMPILE_PARTS}")


def precompile_parts(scenarios):
    """The parts of :func:`precompile` that runs of ``scenarios`` (Scenario objects) use: the
    engine and one loop per composition of the continuous-time ones (the engine first: it
    takes longest), the sampled-data runner if any is sampled."""
    continuous = [sc.components for sc in scenarios if sc.sample_rate is None]
    parts = (["engine"] + [("loop", c) for c in dict.fromkeys(continuous)]) if continuous else []
    return parts + (["sampled"] if len(continuous) < len(scenarios) else [])


def precompile_on(pool, parts, meanwhile=None):
    """Compile ``parts`` on the workers of a ``concurrent.futures`` pool at once, call
    ``meanwhile()`` (if given) while they compile, and wait.

    Compiles nothing for a single part: there is nothing to share out.
    """
    futures = [pool.submit(precompile, part) for part in parts] if len(parts) > 1 else []
    if meanwhile is not None:
        meanwhile()
    for future in futures:
        future.result()
