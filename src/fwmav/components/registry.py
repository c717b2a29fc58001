"""Which component a scenario names: a built-in by name, any other by reference.

``controller = "pd"`` names a built-in (:data:`BUILT_IN`, by kind). Any other value is a
reference to a class:

- ``"paper_pd.py:PaperPD"``: a file, relative to the directory of the scenario file
  that names it (or absolute); it is imported as a module of its own, so it needs no
  package and no installation;
- ``"mypackage.controllers:PaperPD"``: an importable module.

A loaded scenario holds the reference resolved (an absolute path), so that a worker
process or a Dask worker on the same file system loads the same class.
"""
import functools
import hashlib
import importlib
import importlib.util
import sys
from pathlib import Path

from ..errors import ConfigError
from . import (Actuator, AttitudeController, Disturbance, Plant, PositionController,
               Sensor)
from .base import check_update

#: The registered components of each kind, by the name a scenario gives.
BUILT_IN = {
    "attitude": {
        "pd": "fwmav.controllers.pd:PD",
        "model-based": "fwmav.controllers.model_based:ModelBased",
        "nn-full-state": "fwmav.controllers.nn_full_state:NNFullState",
        "nn-output-feedback": "fwmav.controllers.nn_output_feedback:NNOutputFeedback",
        "open-loop": "fwmav.controllers.open_loop:OpenLoopAttitude",
    },
    "position": {"model-based": "fwmav.controllers.position:ModelBasedPosition",
                 "thrust-vector": "fwmav.controllers.thrust_vector:ThrustVector",
                 "open-loop": "fwmav.controllers.open_loop:OpenLoopPosition"},
    "disturbance": {"none": "fwmav.disturbances:NoDisturbance"},
    "plant": {"rigid-body": "fwmav.vehicle.rigid_body:RigidBody",
              "flapping": "fwmav.vehicle.flapping.plant:FlappingWings",
              "flapping-averaged": "fwmav.vehicle.flapping.plant:AveragedFlapping",
              "flapping-motor": "fwmav.vehicle.flapping.motor:MotorWings"},
    "actuator": {"first-order": "fwmav.vehicle.actuators:FirstOrder"},
    "sensor": {"white-noise": "fwmav.vehicle.sensors:WhiteNoise"},
}
BASES = {"attitude": AttitudeController, "position": PositionController,
         "disturbance": Disturbance, "plant": Plant, "actuator": Actuator, "sensor": Sensor}
#: The kinds, in the order a scenario lists its components (``Scenario.components``).
KINDS = tuple(BUILT_IN)
#: What each kind is called in messages.
WORDS = {"attitude": "attitude controller", "position": "position controller",
         "disturbance": "disturbance model", "plant": "plant", "actuator": "actuator model",
         "sensor": "sensor model"}


def is_reference(value, kind="attitude"):
    """True for a ``module:Class`` or ``file.py:Class`` reference (not a built-in name)."""
    return isinstance(value, str) and ":" in value and value not in BUILT_IN[kind]


def resolve_reference(value, base_dir, kind="attitude"):
    """The reference ``value`` with a relative file path made absolute from ``base_dir``."""
    if not is_reference(value, kind):
        return value
    where, _, cls = value.rpartition(":")
    if _is_file(where):
        path = Path(where).expanduser()
        if not path.is_absolute():
            path = Path(base_dir) / path
        return f"{path.resolve()}:{cls}"
    return value


def _is_file(where):
    """True if the module part of a reference is a file path, not a module name."""
    return where.endswith(".py") or "/" in where or "\\" in where


def import_file(name, path):
    """The Python file ``path`` imported as module ``name`` (registered in ``sys.modules``,
    which numba's cache and pickling need); nothing registered if it fails."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def _module_from_file(path):
    if not path.is_file():
        what = ("is a directory, not a Python file" if path.is_dir()
                else "is not a regular file" if path.exists() else "does not exist")
        raise ConfigError(f"component file {path} {what}")
    digest = hashlib.sha256(str(path).encode()).hexdigest()[:12]
    try:
        return import_file(f"fwmav_user_{path.stem.replace('-', '_')}_{digest}", path)
    except Exception as exc:
        raise ConfigError(f"component file {path} failed to import: "
                          f"{type(exc).__name__}: {exc}") from exc


@functools.cache
def load(reference, kind="attitude"):
    """The component class of ``kind`` that ``reference`` (a built-in name or a resolved
    reference) names, checked against its contract; :class:`ConfigError` if it cannot be."""
    built_in, words = BUILT_IN[kind], WORDS[kind]
    target = built_in.get(reference, reference)
    if not isinstance(target, str) or ":" not in target:
        raise ConfigError(f"unknown {words} {reference!r}: give one of "
                          f"{', '.join(built_in)}, or a reference 'file.py:Class' or "
                          f"'module:Class'")
    where, _, cls_name = target.rpartition(":")
    if not where or not cls_name:
        raise ConfigError(f"{words} {reference!r} must name a file or module and a class: "
                          f"'file.py:Class' or 'module:Class'")
    if _is_file(where):
        module = _module_from_file(Path(where))
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as exc:
            raise ConfigError(f"cannot import {where!r} for {words} {reference!r}: "
                              f"{exc}") from None
    cls = getattr(module, cls_name, None)
    if cls is None:
        raise ConfigError(f"{where} has no class {cls_name!r} ({words} {reference!r})")
    base = BASES[kind]
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise ConfigError(f"{reference!r} is not a subclass of "
                          f"fwmav.components.{base.__name__}")
    if cls.Table is None:
        raise ConfigError(f"{cls.__name__} declares no Table (the keys of its table in a "
                          f"scenario; an empty fwmav.schema.Table subclass if it has none)")
    check_update(cls, kind)
    return cls


def component_name(reference, kind="attitude"):
    """The name tables and figures give a component: a built-in's, or its class's."""
    if reference in BUILT_IN[kind]:
        return reference
    cls = load(reference, kind)
    return cls.name or cls.__name__
