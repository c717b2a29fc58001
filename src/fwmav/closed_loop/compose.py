"""The closed loop composed for its components, as generated, cached code.

numba compiles a call to a function it knows at compile time into the caller, inlined,
and caches the result; a function handed over at run time costs an indirect call and
cannot be inlined. So fwmav writes, for each combination of components (attitude and
position controllers, disturbance model, plant, actuators, sensors), small modules that
name them (:mod:`.templates`: one of the controllers, one of the vehicle, one of the loop
of the two, so that loops sharing components share their compiled code): the controllers on a measurement (``control_into``: each component's
``update`` on the views of its declared states and parameters), the vehicle (``vehicle_into``:
the actuators, the plant's wrench, the rigid body with the disturbance model), the sensors
(``sense``) and the continuous-time loop (``evaluate_into``: the controllers on the true
state, then the vehicle). A built-in component and a user's go through the same text.

Each module is written once into fwmav's cache directory (:func:`cache_dir`,
:mod:`fwmav.cache`), under a name that hashes its text, the components' source files and
fwmav's own sources: editing either gives a new module, so numba's on-disk cache, which
tracks a function's own file only, never serves stale code. A second run of the same scenario loads
everything from numba's cache. :func:`loop_source` shows the texts.
"""
import functools
import hashlib
import inspect
import os
import sys
import tempfile
from pathlib import Path

from .. import cache
from ..components.base import block_plan, is_compiled
from ..components.registry import BUILT_IN, KINDS, import_file, load
from ..errors import ConfigError
from . import compile_errors, faults, templates

PACKAGE = cache.PACKAGE


def cache_dir():
    """Where generated loops live: ``loops`` in this version's cache directory
    (:mod:`fwmav.cache`)."""
    path = cache.directory() / "loops"
    path.mkdir(parents=True, exist_ok=True)
    return path


def _view(array, slot, ndim, base):
    """Code of the view of one declared entry: its offset and dims are read from the header."""
    at = f"int(p[{base} + {slot}])"
    if ndim == 0:
        return f"{array}[{at}]" if array == "p" else f"{array}[{at}:{at} + 1]"
    if ndim == 1:
        return f"{array}[{at}:{at} + int(p[{base} + {slot + 1}])]"
    return f"view2({array}, {at}, int(p[{base} + {slot + 1}]), int(p[{base} + {slot + 2}]))"


def _arguments(component, base, x="x", dx="dx"):
    """``name=view`` of every state, rate, parameter and scratch array a component declares
    (``dx=None``: the states without their rates)."""
    args = []
    for s in block_plan(component)[0]:
        if s.role == "state":
            args.append(f"{s.name}={_view(x, s.slot, max(s.ndim, 1), base)}")
            if dx is not None:
                args.append(f"{s.name}_rate={_view(dx, s.slot, max(s.ndim, 1), base)}")
        elif s.role == "param":
            args.append(f"{s.name}={_view('p', s.slot, s.ndim, base)}")
        else:
            args.append(f"{s.name}={_view('work', s.slot, max(s.ndim, 1), base)}")
    return args


def _call(fixed, component, base, indent, **views):
    """The text of one call of a component's ``update``: fixed arguments, then by name."""
    args = list(fixed) + _arguments(component, base, **views)
    pad = " " * indent
    return ("(" + f",\n{pad}".join(args) + ")") if args else "()"


def checked(references, function, *args, at=None):
    """``function(*args)`` (a compiled function, or a decorator compiling its argument);
    components whose laws do not compile in the loop are a :class:`ConfigError` naming
    them, with numba's reason, instead of numba's traceback. ``references``: the
    components, ``{kind: reference}`` or in the order of ``KINDS``. A law that raises
    when the loop is called from Python at time ``at`` (not None) is a
    :class:`~fwmav.errors.ComponentError` naming it (:mod:`.faults`)."""
    from numba.core.errors import NumbaError
    named = references if isinstance(references, dict) else dict(zip(KINDS, references))
    try:
        return function(*args)
    except NumbaError as exc:
        users = {kind: r for kind, r in named.items() if r not in BUILT_IN[kind]}
        laws = [getattr(load(r, kind), law) for kind, r in users.items()
                for law in ("update", "track") if hasattr(load(r, kind), law)]
        raise ConfigError(f"the closed loop of "
                          f"{' and '.join(map(repr, (users or named).values()))} does not "
                          f"compile:\n{compile_errors.explain(exc, laws)}") from None
    except ConfigError:
        raise
    except Exception as exc:        # a law raised (KeyboardInterrupt is not an Exception)
        if at is None:
            raise
        raise faults.component_error(tuple(named.get(k) for k in KINDS), at, exc) from None


def component_update(reference, kind, law="update"):
    """The compiled law (``update``, or a sensor's ``track``) of the component
    ``reference`` of ``kind`` (for generated loops)."""
    return getattr(load(reference, kind), law)


def module_source(name, references):
    """The text of the module ``name`` (``"controllers"``, ``"vehicle"`` or ``"loop"``,
    :mod:`.templates`) of the components ``references`` (``{kind: reference}``)."""
    if name == "loop":
        return templates.LOOP.format(doc="The closed loop of " + _title(references),
                                     references=references)
    refs = {k: references[k] for k in templates.PART_KINDS[name]}
    c = {k: load(r, k) for k, r in refs.items()}
    doc = f"The {name} of " + _title(refs)
    if name == "controllers":
        return templates.CONTROLLERS.format(doc=doc, references=refs,
                                            controllers=_controllers(c["attitude"],
                                                                     c["position"]))
    sen = c["sensor"]
    return templates.VEHICLE.format(
        doc=doc, references=refs,
        disturbance="disturbance_update" + _call(("t", "x[0:12]", "trig"), c["disturbance"],
                                                 "b", 8),
        body=_body(c["plant"]),
        actuator="actuator_update" + _call(("t", "x[0:12]", "trig", "cmd"),
                                           c["actuator"], "b", 8),
        sensor=_call(("t", "x", "noise", "y"), sen, "b", 4, x="state", dx=None),
        track=("    b = int(p[P_SENSOR])\n    sensor_track"
               + _call(("t", "x[0:12]", "trig"), sen, "b", 8) + "\n") if sen.states else "")


def _body(plant):
    """The text of the plant's call and of the body it drives (:data:`templates.RIGID_BODY`
    or, for a plant that moves the body, :data:`templates.MOVED_BODY`)."""
    moves = getattr(plant, "moves_body", False)
    fixed = ("t", "x[0:12]", "trig", "sig[SIG_U:SIG_U + 6]") + (
        ("sig[SIG_D:SIG_D + 6]",) if moves else ())
    text = templates.MOVED_BODY if moves else templates.RIGID_BODY
    return text.format(plant="plant_update" + _call(fixed, plant, "b", 8))


def _title(references):
    return ", ".join(f"{k} {r}" for k, r in references.items())


def _named(attitude, position="model-based", disturbance="none", plant="rigid-body",
           actuator="first-order", sensor="white-noise"):
    return dict(zip(KINDS, (attitude, position, disturbance, plant, actuator, sensor)))


def loop_source(*components, **by_kind):
    """The texts of the three modules of the loop of these components (built-in names or
    references, in the order of ``compose``): ``{"controllers": ..., "vehicle": ...,
    "loop": ...}``."""
    references = _named(*components, **by_kind)
    return {name: module_source(name, references) for name in ("controllers", "vehicle", "loop")}


def _controller(kind, component, ref, external, indent):
    """The call of a controller on its reference ``ref`` (text), or, for one in plain
    Python, its outputs read from ``p[P_EXTERNAL:]``."""
    if not is_compiled(component):
        return f"load3(p, P_EXTERNAL + {external}), load3(p, P_EXTERNAL + {external + 3})"
    fixed = ("t", "y", "trig") + tuple(ref)
    return f"{kind}_update" + _call(fixed, component, "b", indent)


def _store(kind, out, at, ref):
    """A controller's output checked (:mod:`.faults`) and stored into ``sig`` with its
    estimate and the reference it tracked."""
    return (f"    if not finite3({out}):\n        if p[P_CHECK_OUTPUTS] != 0.0:\n"
            f"            raise NonFiniteOutput(\"{kind}\", \"{out}\")\n"
            f"        note_non_finite(p, t, {faults.OUTPUTS.index((kind, out))})\n"
            f"    store3(sig, {out}, SIG_U_CMD + {at})\n    store3(sig, d_hat, SIG_D_HAT + {at})\n"
            f"    store3(sig, {ref}[0], SIG_REF + {at})\n")


def _controllers(att, pos):
    """The body of ``control_into``: both controllers, their commands, estimates and the
    references they tracked into ``sig``. A position controller that steers the thrust
    (``steers_attitude``) runs first and gives the attitude controller its reference."""
    if getattr(pos, "steers_attitude", False):
        return ("    b = int(p[P_POSITION])\n    position_ref = reference(t, p, 3)\n"
                "    force, d_hat, attitude_ref = "
                + _controller("position", pos, ("position_ref", "reference(t, p, 0)"), 6, 8)
                + "\n" + _store("position", "force", 3, "position_ref")
                + "    b = int(p[P_ATTITUDE])\n    torque, d_hat = "
                + _controller("attitude", att, ("attitude_ref",), 0, 8)
                + "\n" + _store("attitude", "torque", 0, "attitude_ref"))
    return ("    b = int(p[P_ATTITUDE])\n    attitude_ref = reference(t, p, 0)\n"
            "    torque, d_hat = " + _controller("attitude", att, ("attitude_ref",), 0, 8)
            + "\n" + _store("attitude", "torque", 0, "attitude_ref")
            + "    b = int(p[P_POSITION])\n    position_ref = reference(t, p, 3)\n"
            "    force, d_hat = " + _controller("position", pos, ("position_ref",), 6, 8)
            + "\n" + _store("position", "force", 3, "position_ref"))


def _digest(references, text):
    # fwmav's own sources are in the name of the directory (fwmav.cache)
    h = hashlib.sha256(text.encode())
    for kind, reference in references.items():
        source = inspect.getsourcefile(load(reference, kind))
        if source and not Path(source).resolve().is_relative_to(PACKAGE):
            h.update(Path(source).read_bytes())
    return h.hexdigest()[:20]


def _damaged(path, text):
    try:
        return path.read_text() != text
    except (OSError, UnicodeDecodeError):
        return True


#: Called with a line of text when a loop of components not yet compiled is written (the
#: command line prints it: numba then compiles for a while, once).
announce = None


def _announce(references):
    if announce is None:
        return
    first = not any((cache.directory() / "numba").glob("*/*.nbi"))
    what = "fwmav and " if first else ""
    announce(f"compiling {what}the closed loop of {_title(references)} (first run "
             f"{'after installing' if first else 'of these components'} only: about "
             f"{'a minute' if first else '20-50 s'} on 2 cores)")


@functools.cache
def _module(name, items):
    # items: the components the module names (all for the loop, its kinds for a part)
    references = dict(items)
    text = module_source(name, references)
    module = f"fwmav_{name}_{_digest(references, text)}"
    if module in sys.modules:
        return sys.modules[module]
    path = cache_dir() / f"{module}.py"
    if name == "loop" and not path.exists():
        _announce(references)
    if not path.exists() or _damaged(path, text):
        # Written aside and linked into place: an existing good file is never replaced
        # (its time stamp keys numba's cache), and a reader never sees half a file. One
        # that does not hold the text (a damaged cache) is replaced.
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{module}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(text)
            if path.exists():
                os.replace(tmp, path)
            else:
                try:
                    os.link(tmp, path)
                except FileExistsError:
                    pass
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    return import_file(module, path)


def part(name, references):
    """The module ``name`` (``"controllers"`` or ``"vehicle"``) of the components
    ``references`` (``{kind: reference}``): written if need be, and imported."""
    return _module(name, tuple((k, references[k]) for k in templates.PART_KINDS[name]))


def compose(attitude, position="model-based", disturbance="none", plant="rigid-body",
            actuator="first-order", sensor="white-noise"):
    """The loop module of these components, written if need be and imported, with its
    controllers' and vehicle's modules (:mod:`.templates`): ``rhs()``, ``held_rhs()``,
    ``evaluate()``, ``plant()``, ``control()``, ``sense()`` (cfuncs), ``evaluate_values``,
    ``control_values`` and ``vehicle_values`` (compiled functions returning arrays, for
    Python)."""
    references = _named(attitude, position, disturbance, plant, actuator, sensor)
    return _module("loop", tuple(references.items()))
