"""Domain randomisation: the sweep's parameter distributions, drawn once per episode.

The distributions are written as the ``[parameters."<field>"]`` tables of a sweep file
(:mod:`fwmav.sweep.spec`): the same fields (any field of the scenario by its dotted name,
a field of the vehicle file with the ``vehicle.`` prefix) and the same distributions
(``uniform``, ``loguniform``, ``normal``, ``integers``, ``values``, with ``size``)::

    {"model_error.inertia_scale": {"uniform": [0.8, 1.2], "size": 3},
     "vehicle.mass": {"normal": [12.4481e-3, 0.5e-3]},
     "disturbance.position.gust.seed": {"integers": [0, 1000000]}}

or the path of a TOML file holding such tables (a sweep file's ``[parameters]``). Each
episode draws every field from the environment's generator (``env.np_random``), in the
order given, as :func:`fwmav.sweep.spec.draw` draws a random sweep's runs.
"""
import os
from pathlib import Path
from types import SimpleNamespace

from ..errors import ConfigError


def distributions(randomize, scenario_path, defaults=None):
    """``{field: distribution}``: ``defaults`` (the task's), then ``randomize`` (a mapping or
    the path of a TOML file with ``[parameters."<field>"]`` tables), which replaces a
    default of the same field; the names and the distributions' centres are checked
    against the scenario's and the vehicle file's fields."""
    from ..config import read_toml
    from ..sweep.spec import check_fields, parameter_tables
    tables = dict(defaults or {})
    source = "randomize"
    if isinstance(randomize, (str, os.PathLike)):
        source = str(randomize)
        if not Path(randomize).exists() and not source.endswith(".toml"):
            raise ConfigError(f"randomize {source!r}: neither a TOML file nor a mapping; give "
                              f"{{{source!r}: {{\"uniform\": [low, high]}}}} to draw a field, or the "
                              f"path of a file of [parameters.\"<field>\"] tables")
        data = read_toml(Path(randomize))
        unknown = sorted(set(data) - {"parameters", "sweep"})
        if unknown:
            raise ConfigError(f"{source}: unknown table [{unknown[0]}]: a randomisation file "
                              f"holds [parameters.\"<field>\"] tables")
        randomize = data.get("parameters", {})
    if randomize is not None:
        if not isinstance(randomize, dict):
            raise ConfigError(f"randomize must map field names to distributions or name a "
                              f"TOML file, got {type(randomize).__name__}")
        tables.update(randomize)
    parameters = parameter_tables(tables, source)
    check_fields(SimpleNamespace(source=source, scenarios=(str(scenario_path),),
                                 parameters=parameters))
    return parameters


def draw_fields(parameters, rng):
    """One draw of every field: ``(scenario overrides, vehicle overrides)``."""
    from ..sweep.spec import draw
    point = draw(parameters, rng, 1)[0] if parameters else {}
    vehicle = {k: v for k, v in point.items() if k.startswith("vehicle.")}
    return {k: v for k, v in point.items() if k not in vehicle}, vehicle
