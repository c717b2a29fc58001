"""What the commands do, as functions: ``fwmav.reproduce``, ``fwmav.check`` and
``fwmav.sweep`` (``fwmav.simulate`` is :func:`fwmav.simulation.simulate`, with ``params``
as ``--param``). They return results; they write no files, except ``sweep``, whose table
is its directory (resumable, as ``fwmav sweep``)."""
from __future__ import annotations

import os

from .errors import ConfigError


def _scenario(scenario, params):
    """``scenario`` loaded with ``params`` (dotted names, as ``--param``) set on it."""
    from .scenarios.model import Scenario, load_scenario
    if isinstance(scenario, Scenario):
        if params:
            raise ConfigError("params set fields of a scenario given by name or path; "
                              "a Scenario object is already loaded")
        return scenario
    if not isinstance(scenario, (str, os.PathLike)):
        raise ConfigError(f"scenario must be a name, a path or a Scenario, got "
                          f"{type(scenario).__name__}")
    return load_scenario(scenario, params or None)


def simulate(scenario, vehicle=None, *, params=None, rtol=None, duration=None,
             callback=None):
    """Simulate a scenario; ``params`` sets its fields by dotted name, as ``--param`` does
    (``params={"attitude.K1": 300.0}``). See :func:`fwmav.simulation.simulate`."""
    from .simulation import simulate as run
    return run(_scenario(scenario, params), vehicle, rtol=rtol, duration=duration,
               callback=callback)


def check(scenario, vehicle=None, *, params=None, **options):
    """The stability conditions of Sec. IV (``fwmav check``); returns the report
    (:func:`fwmav.analysis.stability.check`, whose keywords ``options`` takes)."""
    from .analysis.stability import check as evaluate
    return evaluate(_scenario(scenario, params), vehicle, **options)


def reproduce(which="paper", vehicle=None, *, params=None, duration=None, rtol=None):
    """The four scenarios of the paper (``which="paper"``) or their realistic versions
    (``"realistic"``), as ``fwmav reproduce`` runs them, one after the other in this
    process; returns ``{scenario name: SimulationResult}``. The figures are
    :func:`fwmav.analysis.figures.scenario_figures` and ``comparison_figure`` of these."""
    from .scenarios.model import SCENARIO_SETS
    from .vehicle.model import Vehicle, load_vehicle
    if which not in SCENARIO_SETS:
        raise ConfigError(f"which: give one of {', '.join(SCENARIO_SETS)}, got {which!r}")
    scenarios = [_scenario(name, params) for name in SCENARIO_SETS[which]]
    if not isinstance(vehicle, Vehicle):        # one vehicle for all four, as the command
        vehicle = load_vehicle(vehicle or scenarios[0].vehicle)
    return {s.name: simulate(s, vehicle, rtol=rtol, duration=duration) for s in scenarios}


def sweep(spec, out, *, jobs=2, scheduler=None, batch=2):
    """Run the sweep ``spec`` (a TOML path) into the directory ``out``, resuming what is
    there, as ``fwmav sweep`` does; return its table (a pandas DataFrame, one row a run)."""
    from .sweep.fingerprint import sweep_inputs
    from .sweep.runner import check_options, execute
    from .sweep.spec import load_spec
    from .sweep.store import ResultStore
    check_options(jobs, batch, scheduler)
    loaded = load_spec(spec)
    runs = loaded.runs()
    store = ResultStore(out, sweep_inputs(loaded), len(runs), spec)
    with store.lock:
        execute(runs, store, jobs=jobs, scheduler=scheduler, batch=batch)
        return store.consolidate()
