"""A sweep specification (TOML) and the list of runs it stands for.

::

    [sweep]
    scenarios = ["realistic-model-based", "realistic-nn-full-state"]
    vehicle = "hummingbird-robot"     # default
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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import as_float, read_toml, require
from ..errors import ConfigError

DISTRIBUTIONS = ("uniform", "loguniform", "normal", "integers", "values")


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
    vehicle: str
    mode: str
    samples: int
    seed: int
    duration: float | None
    rtol: float | None
    parameters: dict

    def runs(self):
        """The runs, numbered from 0, scenario by scenario."""
        points = _grid(self.parameters) if self.mode == "grid" else \
            _random(self.parameters, self.samples, self.seed)
        out = []
        for scenario in self.scenarios:
            for point in points:
                out.append(Run(len(out), scenario, self.vehicle, point, self.duration, self.rtol))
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
    rng = np.random.default_rng(seed)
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


def _parameter(name, table, mode, where):
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: give a table such as {{ values = [...] }} or "
                          f"{{ uniform = [low, high] }}")
    kinds = [k for k in DISTRIBUTIONS if k in table]
    unknown = set(table) - set(DISTRIBUTIONS) - {"size"}
    if unknown or len(kinds) != 1:
        raise ConfigError(f"{where}: exactly one of {', '.join(DISTRIBUTIONS)} (and optionally "
                          f"size), got {sorted(table)}")
    kind = kinds[0]
    if mode == "grid" and kind != "values":
        raise ConfigError(f"{where}: a grid sweep needs 'values = [...]'")
    args = table[kind]
    if not isinstance(args, list) or not args:
        raise ConfigError(f"{where} {kind} must be a non-empty list")
    if kind in ("uniform", "loguniform", "normal", "integers"):
        if len(args) != 2:
            raise ConfigError(f"{where} {kind} must be [a, b]")
        a, b = (as_float(x, f"{where} {kind}") for x in args)
        if kind in ("uniform", "integers") and not a < b:
            raise ConfigError(f"{where} {kind} needs low < high")
        if kind == "loguniform" and not 0 < a < b:
            raise ConfigError(f"{where} loguniform needs 0 < low < high")
        if kind == "normal" and not b >= 0:
            raise ConfigError(f"{where} normal needs a non-negative standard deviation")
        args = [int(a), int(b)] if kind == "integers" else [a, b]
    size = table.get("size", 1)
    if not isinstance(size, int) or isinstance(size, bool) or size < 1:
        raise ConfigError(f"{where} size must be a positive integer")
    if size > 1 and kind == "values":
        raise ConfigError(f"{where}: size applies to drawn parameters, give lists in values")
    return {"kind": kind, "args": args, "size": size, "values": table.get("values")}


def spec_from_dict(data, source="sweep"):
    """Validate a parsed sweep file (see the module docstring)."""
    meta = require(data, "sweep", source)
    where = f"{source} [sweep]"
    scenarios = meta.get("scenarios", meta.get("scenario"))
    if isinstance(scenarios, str):
        scenarios = [scenarios]
    if not scenarios or not all(isinstance(s, str) for s in scenarios):
        raise ConfigError(f"{where}: 'scenarios' must list one or more scenario names or paths")
    mode = meta.get("mode", "grid")
    if mode not in ("grid", "random"):
        raise ConfigError(f"{where} mode must be 'grid' or 'random', got {mode!r}")
    samples = meta.get("samples", 1)
    seed = meta.get("seed", 0)
    for key, value in (("samples", samples), ("seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool) or value < (1 if key ==
                                                                             "samples" else 0):
            raise ConfigError(f"{where} {key} must be a {'positive' if key == 'samples' else 'non-negative'} integer")
    duration = meta.get("duration")
    rtol = meta.get("rtol")
    params = data.get("parameters", {})
    parsed = {str(name): _parameter(name, table, mode, f"{source} [parameters.\"{name}\"]")
              for name, table in params.items()}
    return SweepSpec(
        source=str(source), scenarios=tuple(scenarios),
        vehicle=str(meta.get("vehicle", "hummingbird-robot")), mode=mode, samples=samples,
        seed=seed,
        duration=None if duration is None else as_float(duration, f"{where} duration",
                                                        positive=True),
        rtol=None if rtol is None else as_float(rtol, f"{where} rtol", positive=True),
        parameters=parsed)


VEHICLE_FIELDS = {"vehicle.mass", "vehicle.gravity", "vehicle.inertia", "vehicle.inertia_scale"}


def check_fields(spec):
    """Refuse parameter names that a scenario or the vehicle file would silently ignore."""
    from ..config import resolve_data_file
    from ..scenarios.model import DATA_DIR, scenario_fields
    for scenario in spec.scenarios:
        data = read_toml(resolve_data_file(scenario, DATA_DIR, "scenario"))
        controller = data.get("attitude", {}).get("controller")
        known = scenario_fields(controller) | VEHICLE_FIELDS
        unknown = sorted(set(spec.parameters) - known)
        if unknown:
            raise ConfigError(f"{spec.source}: {scenario} ({controller}) has no field "
                              f"{', '.join(map(repr, unknown))}")


def load_spec(path):
    """Read and validate a sweep file, its parameter names included."""
    path = Path(path)
    spec = spec_from_dict(read_toml(path), source=str(path))
    check_fields(spec)
    return spec
