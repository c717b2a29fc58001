"""A sweep specification (TOML) and the list of runs it stands for.

::

    [sweep]
    scenarios = ["realistic-model-based", "realistic-nn-full-state"]
    vehicle = "hummingbird-robot"     # optional: default each scenario's own
    mode = "random"                   # or "grid"
    samples = 200                     # random: runs per scenario
    seed = 0                          # random: seed of the sample
    duration = 20.0                   # optional: override the scenarios' horizon
    rtol = 1e-6                       # optional: override their tolerance

    [parameters."model_error.inertia_scale"]   # any scenario field, by dotted name
    uniform = [0.8, 1.2]
    size = 3                          # one draw per axis
    [parameters."sensors.seed"]
    integers = [0, 1000000]
    [parameters."vehicle.mass"]       # fields of the vehicle file: "vehicle." prefix
    normal = [12.4481e-3, 0.5e-3]

A grid takes the Cartesian product of every parameter's ``values``; a random sweep
draws each parameter from ``uniform``, ``loguniform``, ``normal`` (mean, standard
deviation), ``integers`` (low inclusive, high exclusive) or ``values`` (a uniform
choice). Both list the same runs for every scenario. The runs are numbered, and the
numbering is a pure function of the file, so a sweep can be resumed and its runs can
execute anywhere.
"""
import hashlib
import itertools
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import read_toml
from ..errors import ConfigError
from ..schema.messages import validate
from ..schema.sweep import DISTRIBUTIONS, SweepFile  # noqa: F401 (DISTRIBUTIONS: API)


@dataclass(frozen=True)
class Run:
    """One run of a sweep: a scenario, a vehicle and the fields set on them."""
    run_id: int
    scenario: str
    vehicle: str
    overrides: dict
    duration: float | None
    rtol: float | None

    def scenario_overrides(self):
        return {k: v for k, v in self.overrides.items() if not k.startswith("vehicle.")}

    def vehicle_overrides(self):
        return {k: v for k, v in self.overrides.items() if k.startswith("vehicle.")}


@dataclass(frozen=True)
class SweepSpec:
    source: str
    scenarios: tuple
    vehicle: str | None
    mode: str
    samples: int
    seed: int
    duration: float | None
    rtol: float | None
    parameters: dict
    #: The vehicle of each scenario: ``vehicle``, or the scenario's own if that is None.
    vehicles: tuple = ()

    def runs(self):
        """The runs, numbered from 0, scenario by scenario."""
        points = _grid(self.parameters) if self.mode == "grid" else \
            _random(self.parameters, self.samples, self.seed)
        out = []
        for scenario, vehicle in zip(self.scenarios, self.vehicles):
            for point in points:
                out.append(Run(len(out), scenario, vehicle, point, self.duration, self.rtol))
        return out

    def fingerprint(self):
        """A hash of everything that defines the runs (to refuse resuming another sweep)."""
        runs = [(r.scenario, r.vehicle, r.overrides, r.duration, r.rtol) for r in self.runs()]
        text = json.dumps(runs, sort_keys=True, default=float)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _python(value):
    """numpy scalars and arrays to plain Python, so that TOML-like overrides stay simple."""
    if isinstance(value, np.ndarray):
        return [_python(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _grid(parameters):
    names = list(parameters)
    lists = [parameters[n]["values"] for n in names]
    return [dict(zip(names, combo)) for combo in itertools.product(*lists)] if names else [{}]


def _random(parameters, samples, seed):
    return draw(parameters, np.random.default_rng(seed), samples)


def draw(parameters, rng, samples=1):
    """``samples`` points ``{name: value}`` drawn from ``parameters`` (as
    :meth:`SweepSpec.runs` reads them, :func:`parameter_tables`) with the generator
    ``rng``: one block of draws per parameter, in their order."""
    draws = {}
    for name, p in parameters.items():     # one block of draws per parameter, in file order
        size = (samples, p["size"]) if p["size"] > 1 else (samples,)
        kind, args = p["kind"], p["args"]
        if kind == "uniform":
            v = rng.uniform(args[0], args[1], size)
        elif kind == "loguniform":
            v = np.exp(rng.uniform(np.log(args[0]), np.log(args[1]), size))
        elif kind == "normal":
            v = rng.normal(args[0], args[1], size)
        elif kind == "integers":
            v = rng.integers(args[0], args[1], size)
        else:
            v = np.asarray(args, dtype=object)[rng.integers(0, len(args), size)]
        draws[name] = v
    return [{n: _python(draws[n][i]) for n in parameters} for i in range(samples)]


def parameter_tables(tables, source="parameters"):
    """``{field: distribution}`` validated as the ``[parameters."<field>"]`` tables of a
    sweep file (:class:`fwmav.schema.sweep.Parameter`), in the form :func:`draw` reads."""
    from ..schema.sweep import Parameter
    if not isinstance(tables, dict):
        raise ConfigError(f"{source} must map field names to distributions, e.g. "
                          f"{{'vehicle.mass': {{'normal': [0.0124, 0.0005]}}}}; got "
                          f"{type(tables).__name__}")
    out = {}
    for name, table in tables.items():
        out[str(name)] = _parameter(validate(Parameter, table, f'{source} [parameters."{name}"]'))
    return out


def _parameter(table):
    """The validated ``[parameters."<field>"]`` table as the dict :meth:`SweepSpec.runs` reads."""
    kind = table.kind
    args = list(getattr(table, kind))
    if kind in ("uniform", "loguniform", "normal"):
        args = [float(a) for a in args]
    return {"kind": kind, "args": args, "size": table.size, "values": table.values}


#: The most runs a sweep may list (about a month of 20 s runs on two cores); and the most
#: numbers one drawn parameter may take per run (a 3x3 matrix).
MAX_RUNS = 1_000_000
MAX_SIZE = 9


def _check_size(meta, parameters, scenarios, source):
    where = f"{source} [sweep]"
    for name, p in parameters.items():
        if p["size"] > MAX_SIZE:
            raise ConfigError(f'{source} [parameters."{name}"] size must be at most {MAX_SIZE} '
                              f"(the numbers of a 3x3 matrix), got {p['size']}")
    if meta.mode == "grid":
        runs = math.prod(len(p["values"]) for p in parameters.values()) if parameters else 1
    else:
        runs = meta.samples
    runs *= len(scenarios)
    if runs > MAX_RUNS:
        raise ConfigError(f"{where}: {runs:.3g} runs, more than the {MAX_RUNS:,} a sweep may "
                          f"list: give fewer samples or values, or split the sweep")


def spec_from_dict(data, source="sweep"):
    """Validate a parsed sweep file against :class:`fwmav.schema.sweep.SweepFile` (see the
    module docstring)."""
    file = validate(SweepFile, data, source)
    meta = file.sweep
    scenarios = [meta.scenarios] if isinstance(meta.scenarios, str) else meta.scenarios
    parameters = {name: _parameter(p) for name, p in file.parameters.items()}
    _check_size(meta, parameters, scenarios, source)
    if meta.vehicle is None:
        from ..scenarios.model import load_scenario
        vehicles = tuple(load_scenario(s).vehicle for s in scenarios)
    else:
        vehicles = (meta.vehicle,) * len(scenarios)
    return SweepSpec(
        source=str(source), scenarios=tuple(scenarios), vehicle=meta.vehicle, mode=meta.mode,
        samples=meta.samples, seed=meta.seed,
        duration=None if meta.duration is None else float(meta.duration),
        rtol=None if meta.rtol is None else float(meta.rtol),
        parameters=parameters, vehicles=vehicles)


def _examples(p):
    """Values that stand for a parameter when its type is checked: its ``values``, or the
    centre of its distribution (``size`` times for a drawn vector)."""
    if p["kind"] == "values":
        return list(p["values"])
    a, b = p["args"]
    centre = {"uniform": 0.5 * (a + b), "loguniform": (a * b) ** 0.5, "normal": a,
              "integers": a}[p["kind"]]
    return [centre if p["size"] == 1 else [centre] * p["size"]]


def check_fields(spec):
    """Refuse parameter names that a scenario or the vehicle file does not have (they would
    change nothing), and values their field cannot take; names and types come from the
    declarations (:mod:`fwmav.schema`)."""
    from ..scenarios.model import load_scenario
    from ..schema.fields import nearest_field, scenario_fields, value_problem, vehicle_fields
    for scenario in spec.scenarios:
        components = load_scenario(scenario).components
        controller = components[0]
        known = {**scenario_fields(*components), **vehicle_fields()}
        for name, p in spec.parameters.items():
            where = f'{spec.source}: [parameters."{name}"]'
            if name not in known:
                raise ConfigError(f"{where}: {scenario} ({controller}) has no field {name!r}"
                                  f"{nearest_field(name, known)}")
            for value in _examples(p):
                problem = value_problem(known[name], value)
                if problem:
                    what = "values" if p["kind"] == "values" else f"{p['kind']} (its centre)"
                    raise ConfigError(f"{where} {what}: {name} {problem}")


def check_pairs(spec):
    """Refuse a scenario that cannot run on its vehicle, or with the sweep's duration or
    tolerance (:func:`fwmav.simulation.check_run`), before any run is made."""
    from ..scenarios.model import load_scenario
    from ..simulation import check_run
    from ..vehicle.model import load_vehicle
    for scenario, vehicle in dict.fromkeys(zip(spec.scenarios, spec.vehicles)):
        try:
            check_run(load_scenario(scenario), load_vehicle(vehicle), rtol=spec.rtol,
                      duration=spec.duration)
        except ConfigError as exc:
            raise ConfigError(f"{spec.source}: {scenario} on {vehicle}: {exc}") from None


def check_vehicles(spec):
    """Refuse a sweep in which a run's vehicle is not a valid vehicle (a swept
    ``vehicle.mass`` that no longer equals the flapping vehicle's parts, say), before any
    run is made: every distinct vehicle the runs draw is built and checked."""
    from .runner import run_vehicle
    runs = [r for r in spec.runs() if r.vehicle_overrides()]
    bad, first = 0, None
    for key, group in _by_vehicle(runs).items():
        try:
            run_vehicle(group[0])
        except ConfigError as exc:
            bad += len(group)
            first = first or (group[0], exc)
    if first:
        run, exc = first
        values = ", ".join(f"{k}={v!r}" for k, v in run.vehicle_overrides().items())
        raise ConfigError(f"{spec.source}: {bad} of {len(spec.runs())} runs have a vehicle "
                          f"that is not valid; the first, run {run.run_id} ({values}): {exc}")


def _by_vehicle(runs):
    groups = {}
    for run in runs:
        key = (run.vehicle, repr(sorted(run.vehicle_overrides().items())))
        groups.setdefault(key, []).append(run)
    return groups


def load_spec(path):
    """Read and validate a sweep file: its parameter names, and each scenario on its
    vehicle."""
    if not isinstance(path, (str, os.PathLike)) or not str(path).strip():
        raise ConfigError(f"a sweep specification is a path to a TOML file, got {path!r}")
    path = Path(path)
    spec = spec_from_dict(read_toml(path), source=str(path))
    check_fields(spec)
    check_vehicles(spec)
    check_pairs(spec)
    return spec
