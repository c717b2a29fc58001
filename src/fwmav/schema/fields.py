"""The fields of each file format by dotted name, as ``--param`` and sweeps name them.

>>> "attitude.Kp" in scenario_fields("pd"), "attitude.K1" in scenario_fields("pd")
(True, False)
"""
import typing
from functools import lru_cache

from .base import value_message
from .scenario import ATTITUDE_TABLES, ScenarioFile
from .tree import closest, leaves, tables
from .vehicle import VehicleFile

#: The attitude controllers a scenario may name, from the declaration.
ATTITUDE_CONTROLLERS = tuple(typing.get_args(t.model_fields["controller"].annotation)[0]
                             for t in ATTITUDE_TABLES)


def _choose(controller):
    return lambda tagged: tagged.members.get(controller)


def _model(components):
    built_in = ("model-based", "none", "rigid-body", "first-order", "white-noise")  # defaults
    if components[0] in ATTITUDE_CONTROLLERS and components[1:] == built_in[:len(components) - 1]:
        return ScenarioFile
    from ..scenarios.components import scenario_model    # a user's component (a reference)
    return scenario_model(*components)


def scenario_fields(controller, *others):
    """``{dotted name: field}`` of every value a scenario with this attitude controller
    (a built-in name or a resolved reference to a component) has; ``others``: its position
    controller, disturbance model, plant, actuators and sensors, if not the built-in ones."""
    return leaves(_model((controller,) + others), _choose(controller))


def scenario_tables(controller, *others):
    """The dotted names of the tables of such a scenario (``attitude``, ``sensors``, …)."""
    return tables(_model((controller,) + others), _choose(controller))


def vehicle_fields():
    """``{dotted name: field}`` of a vehicle file (``vehicle.mass``, …)."""
    return leaves(VehicleFile)


def vehicle_tables():
    return tables(VehicleFile)


def nearest_field(name, known):
    """``; did you mean 'x'?`` for the dotted name nearest to ``name``, or ``""``: a field
    whose last part is ``name``'s (``attitude.epsilon`` ->
    ``attitude.high_gain_observer.epsilon``; of several, one in the same first table), else
    the nearest by its whole text, else by its last part (``duraton`` ->
    ``scenario.duration``)."""
    head, _, tail = name.rpartition(".")
    same = [k for k in sorted(known) if k.rsplit(".", 1)[-1] == tail and k != name]
    if same:
        first = head.partition(".")[0]
        near = next((k for k in same if k.partition(".")[0] == first), same[0])
        return f"; did you mean {near!r}?"
    near = closest(name, sorted(known))
    if near is None:
        last = {}
        for k in sorted(known):
            last.setdefault(k.rsplit(".", 1)[-1], k)
        part = closest(name.rsplit(".", 1)[-1], last)
        near = None if part is None else last[part]
    return f"; did you mean {near!r}?" if near else ""


@lru_cache(maxsize=None)
def _adapter(field):
    from pydantic import ConfigDict, TypeAdapter
    annotation = field.annotation
    if field.metadata:
        annotation = typing.Annotated[(annotation, *field.metadata)]
    return TypeAdapter(annotation, config=ConfigDict(strict=True, allow_inf_nan=False))


def value_problem(field, value):
    """Why ``value`` is not valid for ``field`` (its type and range), or None."""
    from pydantic import ValidationError
    try:
        _adapter(field).validate_python(value)
    except ValidationError as exc:
        return value_message(exc.errors()[0])
    return None
