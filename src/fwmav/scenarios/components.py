"""Which components a scenario file names, and the file format that names them.

A scenario names its attitude controller in ``[attitude] controller``, its position
controller in ``[position] controller``, its disturbance model in
``[disturbance.model] component``, its plant in ``[plant] model``, its actuators in
``[actuators] model`` and its sensors in ``[sensors] model``: a built-in's name or a reference to a user's class
(:mod:`fwmav.components.registry`). The format of a file that names a user's component is
the shipped one with that component's ``Table`` in its place (:func:`scenario_model`).
"""
import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

from ..components.registry import BUILT_IN, WORDS, is_reference, load, resolve_reference
from ..schema.scenario import ScenarioFile

#: Where a scenario names each kind of component: (table path, key).
SLOTS = {"attitude": (("attitude",), "controller"), "position": (("position",), "controller"),
         "disturbance": (("disturbance", "model"), "component"), "plant": (("plant",), "model"),
         "actuator": (("actuators",), "model"), "sensor": (("sensors",), "model")}
#: The component of each kind a scenario that names none has.
DEFAULTS = {"position": "model-based", "disturbance": "none", "plant": "rigid-body",
            "actuator": "first-order", "sensor": "white-noise"}


#: The attitude controllers of the shipped file format's tagged union.
DECLARED_ATTITUDE = ("pd", "model-based", "nn-full-state", "nn-output-feedback")


def _with_table(model, path, table, description):
    """``model`` with the table at ``path`` (a tuple of keys) replaced by ``table``."""
    from pydantic import Field, create_model
    if len(path) > 1:
        inner = model.model_fields[path[0]].annotation
        table = _with_table(inner, path[1:], table, description)
        description = model.model_fields[path[0]].description
    return create_model(model.__name__, __base__=model, __doc__=model.__doc__,
                        **{path[0]: (table, Field(default_factory=table,
                                                  description=description)
                                     if model.model_fields[path[0]].default_factory
                                     else Field(description=description))})


@functools.cache
def scenario_model(attitude, position="model-based", disturbance="none", plant="rigid-body",
                   actuator="first-order", sensor="white-noise"):
    """The model of a scenario file that names these components (built-in names or
    resolved references).

    The paper's share :class:`fwmav.schema.scenario.ScenarioFile` (a tagged union on the
    attitude ``controller``); a user's component, or a built-in other than the default of
    its kind (the ``flapping`` plant), gets the same file format with its own ``Table`` in
    its place (``[attitude]``, ``[position]``, ``[disturbance.model]``,
    ``[plant]``, ``[actuators]`` or ``[sensors]``).
    """
    from pydantic import Field, create_model
    model = ScenarioFile
    for kind, reference in zip(SLOTS, (attitude, position, disturbance, plant, actuator,
                                                sensor)):
        if not has_own_table(reference, kind):
            continue
        component = load(reference, kind)
        path, key = SLOTS[kind]
        table = create_model(component.__name__, __base__=component.Table,
                             __doc__=component.Table.__doc__ or component.__doc__,
                             **{key: (Literal[reference], Field(
                                 description=f"the {WORDS[kind]}: a reference"))})
        model = _with_table(model, path, table, f"the {WORDS[kind]}")
    return model


def has_own_table(reference, kind):
    """True if the component ``reference`` of ``kind`` brings its table into the file
    format: a user's (a reference), or a built-in other than the one the shipped format
    declares (the attitude controllers are all declared there, a tagged union)."""
    if is_reference(reference, kind):
        return True
    if kind == "attitude":
        return reference in BUILT_IN[kind] and reference not in DECLARED_ATTITUDE
    return reference in BUILT_IN[kind] and reference != DEFAULTS[kind]


def _named(data, path, key):
    table = data
    for k in path:
        table = table.get(k) if isinstance(table, Mapping) else None
    return table.get(key) if isinstance(table, Mapping) else None


def component_references(data, source):
    """``{kind: what the scenario names}`` for each kind of component, a user's reference
    resolved from the directory of ``source``; None where the file names none."""
    base = Path(str(source)).parent if source != "scenario" else Path.cwd()
    out = {}
    for kind, (path, key) in SLOTS.items():
        value = _named(data, path, key)
        out[kind] = resolve_reference(value, base, kind) if is_reference(value, kind) \
            else value
    return out


def set_reference(data, path, key, value):
    data = dict(data)
    if len(path) == 1:
        data[path[0]] = {**data[path[0]], key: value}
    else:
        data[path[0]] = set_reference(data[path[0]], path[1:], key, value)
    return data
