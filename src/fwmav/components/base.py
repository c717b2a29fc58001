"""What a component of the closed loop declares: its states, its parameters, its law.

A component is a class. It declares, as data,

- ``Table``: the keys of its table in a scenario file, a :class:`fwmav.schema.Table`
  (pydantic) with units and validation, as every file format of fwmav is declared;
- ``states``: the states it integrates, ``{name: State(shape)}``;
- ``parameters``: the constants its compiled law reads, ``{name: Param(shape)}``;
- ``scratch``: work arrays its law may write, ``{name: Param(shape)}``;

and provides the compiled law ``update`` plus, where the defaults do not do,
Python hooks that turn the validated table into values (``dims``, ``values``,
``initial``). A shape entry is an integer or the name of a dimension that
``dims()`` gives (``("nodes", 3)``). Where each state and parameter sits in the
closed-loop state ``x`` and the parameter vector ``p`` is derived from these
declarations (:func:`block_plan`, :func:`pack_block`), never numbered by hand.
docs/extending.md is the contract of each kind of component.
"""
import inspect
import keyword
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..errors import ConfigError

#: The absolute tolerance of a state per unit of the run's relative tolerance, unless its
#: component declares another (:class:`State`).
ATOL_PER_RTOL = 1e-3


def compiled(function=None, **options):
    """The decorator of a component's compiled law: ``numba.njit`` with fwmav's settings.

    Cached on disk, ``error_model="numpy"`` (a division by zero gives inf/NaN, which the
    integrator reports), and inlined into the closed loop that calls it, so that the
    array views it is handed cost nothing (:mod:`fwmav.linalg3`).
    """
    settings = dict(cache=True, error_model="numpy", inline="always")
    settings.update(options)
    if function is None:
        return njit(**settings)
    return njit(**settings)(function)


@dataclass(frozen=True)
class State:
    """One integrated state of a component: its shape, meaning and tolerance.

    ``atol`` is its absolute tolerance per unit of the run's relative tolerance (the
    integrator's ``atol = atol · rtol`` on these entries).
    """
    shape: object = 3
    doc: str = ""
    unit: str = ""
    atol: float = ATOL_PER_RTOL


@dataclass(frozen=True)
class Param:
    """One constant (or, under ``scratch``, one work array) of a component's law."""
    shape: object = ()
    doc: str = ""
    unit: str = ""


@dataclass(frozen=True)
class Context:
    """What a component's hooks may read when a run is built.

    ``y0``: the plant state at t = 0 (angles, rates, position, velocity);
    ``reference0``: value, rate and acceleration at t = 0 of the reference of the
    component's loop (attitude (78) or position (79)).
    """
    scenario: object
    vehicle: object
    y0: np.ndarray
    reference0: tuple


class Component:
    """Base of every kind of component; see the module docstring."""
    name = None
    description = ""
    Table = None
    states = {}
    parameters = {}
    scratch = {}
    update = None

    @classmethod
    def dims(cls, table, context):
        """Sizes of the named dimensions of the declared shapes (e.g. ``{"nodes": 16}``)."""
        return {}

    @classmethod
    def values(cls, table, context):
        """The parameters' values: by default the table's fields of the same names, read
        as the file formats write them (a number for a 3×3 parameter is that number
        times I, a list of 3 its diagonal; a number for a 3-vector is every axis)."""
        return {name: table_value(getattr(table, name), _shape(p.shape))
                for name, p in cls.parameters.items()}

    @classmethod
    def initial(cls, table, context, values):
        """The states' values at t = 0: by default zero."""
        return {}

    @classmethod
    def conditions(cls, table, context, values):
        """Conditions for ``fwmav check``: ``[(name, margin), ...]``, each holding when its
        margin is positive (e.g. ``("design poles in the left half-plane", -max Re λ)``);
        None: it states none, and ``check`` says so."""
        return None


def table_value(value, shape):
    """A value of a file table as an array of ``shape``, in the file formats' shorthands."""
    from ..schema.base import matrix, vector
    if shape == (3, 3):
        return matrix(value)
    if shape == (3,):
        return vector(value)
    return np.asarray(value, dtype=float)


def _entries(component):
    return ([("state", n, d) for n, d in component.states.items()]
            + [("param", n, d) for n, d in component.parameters.items()]
            + [("scratch", n, d) for n, d in component.scratch.items()])


def _shape(declared):
    return (declared,) if isinstance(declared, (int, str)) else tuple(declared)


@dataclass(frozen=True)
class Slot:
    """Where the header of ``p`` holds one entry: offset at ``slot``, then its dims."""
    role: str
    name: str
    ndim: int
    slot: int


def block_plan(component):
    """The header of a component's block of ``p``, from its declarations: one slot for the
    offset of each entry (state in ``x``, parameter in ``p``, scratch in ``work``) and
    one for each of its dimensions."""
    plan, slot = [], 0
    for role, name, declared in _entries(component):
        ndim = len(_shape(declared.shape))
        if ndim > 2:
            raise ConfigError(f"{component.__name__}: {role} {name!r} has {ndim} dimensions; "
                              f"at most 2 are supported")
        plan.append(Slot(role, name, ndim, slot))
        slot += 1 + ndim
    return tuple(plan), slot


@dataclass
class Block:
    """A component's states, parameters and scratch laid out for one run."""
    header: np.ndarray
    data: np.ndarray
    state_names: list = field(default_factory=list)
    state_atol: list = field(default_factory=list)
    state_size: int = 0
    scratch_size: int = 0
    initial: np.ndarray = None


def resolve(component, role, name, declared, dims):
    """The shape of one entry with its named dimensions replaced by ``dims``."""
    out = []
    for d in _shape(declared):
        if isinstance(d, str):
            if d not in dims:
                raise ConfigError(f"{component.__name__}: {role} {name!r} has dimension "
                                  f"{d!r}, which dims() does not give")
            d = dims[d]
        out.append(int(d))
    return tuple(out)


def pack_block(component, values, dims, initial, state_start, p_start):
    """Lay out a component for a run: the header and data of its block of ``p`` (which
    starts at ``p_start``), with its states from ``state_start`` in ``x``."""
    plan, header_size = block_plan(component)
    header = np.zeros(header_size)
    data, names, atol = [], [], []
    x_at, p_at, w_at = state_start, p_start + header_size, 0
    init = []
    for (role, name, declared), slot in zip(_entries(component), plan):
        shape = resolve(component, role, name, declared.shape, dims)
        size = int(np.prod(shape)) if shape else 1
        header[slot.slot + 1:slot.slot + 1 + slot.ndim] = shape
        if role == "state":
            header[slot.slot] = x_at
            x_at += size
            v = np.broadcast_to(np.asarray(initial.get(name, 0.0), dtype=float), shape)
            init.append(v.ravel())
            names += [f"{name}[{i}]" for i in range(size)] if shape else [name]
            atol += [declared.atol] * size
        elif role == "param":
            value = _value(component, name, values, shape)
            header[slot.slot] = p_at
            p_at += size
            data.append(value.ravel())
        else:
            header[slot.slot] = w_at
            w_at += size
    return Block(header, np.concatenate(data) if data else np.zeros(0), names, atol,
                 x_at - state_start, w_at, np.concatenate(init) if init else np.zeros(0))


def _value(component, name, values, shape):
    if name not in values:
        raise ConfigError(f"{component.__name__}.values() gives no value for parameter {name!r}")
    try:
        value = np.asarray(values[name], dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(f"{component.__name__}: parameter {name!r} is not numeric: "
                          f"{values[name]!r}") from None
    if value.shape != shape:
        try:
            value = np.broadcast_to(value, shape) if value.ndim == 0 else value.reshape(shape)
        except ValueError:
            raise ConfigError(f"{component.__name__}: parameter {name!r} has shape "
                              f"{value.shape}, declared {shape}") from None
    return value


def update_arguments(component, rates=True):
    """The keyword arguments ``update`` receives after ``(t, y, trig, ref)``, in order:
    each state and its rate (``<name>_rate``; not with ``rates=False``), each parameter,
    each scratch array."""
    names = []
    for role, name, _ in _entries(component):
        names += [name, f"{name}_rate"] if role == "state" and rates else [name]
    return names


def _check_signature(component, law, fixed, want):
    got = list(inspect.signature(law).parameters)
    fixed = list(fixed)
    if got[:len(fixed)] != fixed or sorted(got[len(fixed):]) != sorted(want):
        raise ConfigError(f"{component.__name__}.{law.__name__} must take "
                          f"({', '.join(fixed + list(want))}) (the last ones in any order), "
                          f"got ({', '.join(got)})")


FIXED_ARGUMENTS = {"attitude": ("t", "y", "trig", "ref"), "position": ("t", "y", "trig", "ref"),
                   "disturbance": ("t", "x", "trig"), "plant": ("t", "x", "trig", "u"),
                   "actuator": ("t", "x", "trig", "u"), "sensor": ("t", "x", "noise", "y")}


def fixed_arguments(component, kind):
    """The arguments ``update`` takes before its declared ones: those of its kind, and for a
    position controller that steers the attitude (``steers_attitude``) ``attitude_ref``,
    the scenario's attitude reference (78), and for a plant that moves the body itself
    (``moves_body``) ``d``, the disturbance it feels."""
    steers = kind == "position" and getattr(component, "steers_attitude", False)
    if kind == "plant" and getattr(component, "moves_body", False):
        return FIXED_ARGUMENTS[kind] + ("d",)
    return FIXED_ARGUMENTS[kind] + (("attitude_ref",) if steers else ())


def is_compiled(component):
    """True if the component's ``update`` is compiled (numba), False for plain Python."""
    return hasattr(component.update, "py_func")


#: The kinds whose ``update`` may be plain Python (called once per sample of a
#: sampled-data run).
PYTHON_KINDS = ("attitude", "position")


def check_update(component, kind):
    """Refuse a component whose ``update`` does not take exactly what it declares."""
    update = component.update
    py = getattr(update, "py_func", update)
    if not callable(py):
        raise ConfigError(f"{component.__name__}.update must be a function, got "
                          f"{type(update).__name__}")
    if not is_compiled(component) and kind not in PYTHON_KINDS:
        raise ConfigError(f"{component.__name__}.update must be compiled: decorate it with "
                          f"@fwmav.components.compiled (numba); only controllers may be "
                          f"plain Python")
    if isinstance(py, staticmethod):
        py = py.__func__
    fixed = fixed_arguments(component, kind)
    if len(fixed) > len(FIXED_ARGUMENTS[kind]) and not is_compiled(component):
        raise ConfigError(f"{component.__name__}.update must be compiled: a position "
                          f"controller that steers the attitude runs inside the loop")
    for role, name, _ in _entries(component):
        for n in (name, f"{name}_rate") if role == "state" else (name,):
            if not n.isidentifier() or keyword.iskeyword(n) or n in fixed or n == "b":
                raise ConfigError(f"{component.__name__}: {role} name {n!r} cannot be an "
                                  f"argument of update (a Python identifier, not a keyword "
                                  f"nor one of {', '.join(fixed + ('b',))})")
    if kind != "sensor":
        return _check_signature(component, py, fixed, update_arguments(component))
    # A sensor reads its states at a sample (update) and integrates them between samples
    # (track, with their rates), like an analog filter before the sampler.
    _check_signature(component, py, fixed, update_arguments(component, rates=False))
    if component.states:
        track = getattr(component, "track", None)
        if not hasattr(track, "py_func"):
            raise ConfigError(f"{component.__name__} declares states ({', '.join(component.states)}"
                              f") but no compiled track(t, x, trig, ...) to integrate them")
        _check_signature(component, track.py_func, ("t", "x", "trig"),
                         update_arguments(component))


def views(component, p, base, x, dx, work):
    """The keyword arguments of ``update`` as NumPy views of ``x``, ``dx``, ``p`` and
    ``work`` (the block's header at ``p[base]``): what a plain-Python ``update`` receives."""
    out = {}

    def cut(array, at, dims):
        size = int(np.prod(dims)) if dims else 1
        view = array[at:at + size]
        return view.reshape(dims) if len(dims) > 1 else view

    for s in block_plan(component)[0]:
        at = int(p[base + s.slot])
        dims = tuple(int(d) for d in p[base + s.slot + 1:base + s.slot + 1 + s.ndim])
        if s.role == "state":
            out[s.name], out[f"{s.name}_rate"] = cut(x, at, dims), cut(dx, at, dims)
        elif s.role == "param":
            out[s.name] = float(p[at]) if s.ndim == 0 else cut(p, at, dims)
        else:
            out[s.name] = cut(work, at, dims)
    return out
