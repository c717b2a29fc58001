"""A component's law that fails during a run: recorded by the compiled loop, then named.

The laws compiled into a loop (:mod:`.compose`) run inside numba's first-class functions
(cfuncs), which cannot pass an exception on: numba would print "Exception ignored" and
return whatever its registers held. So each entry point of a generated loop catches what
its components raise, returns NaN (the run stops there) and records the first failure in
``p`` (:func:`record`): its time, where the loop was called (the codes below) and the
arguments of that call. The loop's guard then stops the run (``component_error``). An
output that is not finite raises :class:`~fwmav.errors.NonFiniteOutput` in the generated
code, right after the component's call, so it takes the same path (``non_finite``) --
where the loop is called at a state the run has reached (the controllers and sensors at a
sample, the plant where the sampled-data loop records it: ``p[P_CHECK_OUTPUTS]``), not at
the trial states of an integrator's step, which the step rejects if their derivative is not
finite, as it did before (an output such as ``arcsin`` of a trial state beyond 1 is not a
law's failure).

After the run, :func:`failure` calls the same compiled code from Python with the recorded
arguments: there numba raises the law's own exception, with its message and the user's
file and line, which the run's message quotes. A law written in plain Python is called
through :func:`call_python`, which reports its exception the same way.
"""
import sysconfig
import traceback
from pathlib import Path

import numpy as np
from numba import njit

from ..errors import ComponentError, NonFiniteOutput, describe_exception
from ..status import Outcome
from .layout import FAULT_EXTRA, P_CHECK_OUTPUTS, P_FAULT, P_SUSPECT

# where the loop was called when a law failed (p[P_FAULT + 1])
LOOP, CONTROL, SENSE, HELD, PLANT = 1, 2, 3, 4, 5

#: The outputs the loop checks, in the order of their codes (``note_non_finite(p, t, code)``
#: in the generated loops: :mod:`.compose`, :mod:`.templates`).
OUTPUTS = (("attitude", "torque"), ("position", "force"), ("actuator", "applied input"),
           ("disturbance", "disturbance"), ("plant", "wrench"), ("plant", "acceleration"),
           ("sensor", "measurement"))

#: How a message names each kind of component.
NAMES = {"attitude": "attitude controller", "position": "position controller",
         "disturbance": "disturbance model", "plant": "plant", "actuator": "actuators",
         "sensor": "sensors"}
_PACKAGE = Path(__file__).resolve().parents[1]


@njit(cache=True, error_model="numpy")
def record(p, where, t, x, a, b):
    """Record the first failure of a law in ``p``: time ``t``, ``where`` (a code above),
    the closed-loop state ``x`` and up to 12 values each of ``a`` and ``b`` (the measurement,
    the noise draws or the command of the call). A call on a state that is no longer finite
    records nothing: the run has diverged, and that is no law's fault."""
    if p[P_FAULT + 1] != 0.0:
        return
    for v in (x, a):
        for i in range(v.size):
            if not np.isfinite(v[i]):
                return
    p[P_FAULT] = t
    p[P_FAULT + 1] = where
    at = int(p[P_FAULT + 2])
    if at <= 0 or at + x.size + FAULT_EXTRA > p.size:
        return
    p[at:at + x.size] = x
    for i in range(min(a.size, 12)):
        p[at + x.size + i] = a[i]
    for i in range(min(b.size, 12)):
        p[at + x.size + 12 + i] = b[i]


@njit(cache=True, error_model="numpy")
def note_non_finite(p, t, code):
    """Note the first output (``OUTPUTS[code]``) found not finite where the loop does not
    check outputs (an integrator's trial state): the run goes on, the step is rejected, and
    if the run then fails this names the likely cause (:func:`suspect`)."""
    if p[P_SUSPECT] == 0.0:
        p[P_SUSPECT] = code + 1.0
        p[P_SUSPECT + 1] = t


def clear(p):
    """Forget a recorded failure (before ``p`` serves another run)."""
    p[P_FAULT:P_FAULT + 2] = 0.0
    p[P_SUSPECT:P_SUSPECT + 2] = 0.0


def suspect(run, p):
    """``(time, message)`` of the first output found not finite at a trial state of the
    run, or None."""
    code = int(p[P_SUSPECT])
    if code == 0:
        return None
    kind, output = OUTPUTS[code - 1]
    return (float(p[P_SUSPECT + 1]),
            f"the {NAMES[kind]} {_reference(run, kind)} returned a non-finite {output}")


def failure(run, p):
    """The failure a law recorded in ``p`` during ``run``: ``(outcome, time, message)``,
    or None if none failed.

    The recorded call is made again from Python (on a copy of ``p``), where the law's
    exception comes out whole: ``component_error`` and the law's exception, or
    ``non_finite`` and the output that was not finite.
    """
    where = int(p[P_FAULT + 1])
    if where == 0:
        return None
    t, n = float(p[P_FAULT]), run.x0.size
    at = int(p[P_FAULT + 2])
    if at <= 0:
        return (Outcome.COMPONENT_ERROR, t,
                "a component's law raised an error (its arguments were not recorded)")
    x, a, b = (p[at:at + n].copy(), p[at + n:at + n + 12].copy(),
               p[at + n + 12:at + n + 24].copy())
    q = p.copy()
    clear(q)
    q[P_CHECK_OUTPUTS] = 1.0
    loop = run.loop
    try:
        if where == CONTROL:
            loop.control_values(t, a, x, q, np.zeros(n))
        elif where == SENSE:
            loop.sense_into(t, a, x, b, q, np.empty(12))
        elif where in (HELD, PLANT):
            loop.vehicle_values(t, x, a[:6].copy(), q, np.zeros(n))
        else:
            loop.evaluate_values(t, x, q, np.zeros(n))
    except NonFiniteOutput as exc:
        kind, output = exc.args
        return (Outcome.NON_FINITE, t, f"the {NAMES[kind]} {_reference(run, kind)} returned "
                                       f"a non-finite {output}")
    except Exception as exc:       # the law's own exception
        kind = blame(run.scenario.components, exc)
        frames = user_frames(exc)
        who = (f"the {NAMES[kind]} {_reference(run, kind)}" if kind
               else "a component's law")
        return (Outcome.COMPONENT_ERROR, t,
                f"{who} raised {describe_exception(exc)}" + (f"\n{frames}" if frames else ""))
    return (Outcome.COMPONENT_ERROR, t, "a component's law raised an error, and not again "
                                        "when called with the same arguments")


def call_python(update, kind, reference, t, *args, **kwargs):
    """``update(t, *args, **kwargs)`` of a law written in plain Python: its two outputs as
    two 3-tuples of floats. Whatever it raises (``SystemExit`` included; not
    ``KeyboardInterrupt``), or a return of another shape, is a :class:`ComponentError`
    naming the component, with the user's own frames."""
    try:
        out = update(t, *args, **kwargs)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:
        raise ComponentError(NAMES[kind], reference, t, exc, user_frames(exc)) from None
    try:
        first, second = out
        return _three(first), _three(second)
    except (TypeError, ValueError):
        shown = repr(out)
        shown = shown if len(shown) <= 80 else shown[:77] + "..."
        raise ComponentError(NAMES[kind], reference, t, TypeError(
            f"update returned {shown}; an update returns two 3-tuples of floats (the "
            f"{'torque' if kind == 'attitude' else 'force'} and its disturbance estimate; "
            f"docs/extending.md)")) from None


def _three(values):
    if isinstance(values, (str, bytes)) or len(values) != 3:
        raise TypeError
    return tuple(float(v) for v in values)


def _reference(run, kind):
    from ..components.registry import KINDS
    return dict(zip(KINDS, run.scenario.components))[kind]


def blame(components, exc):
    """The kind of the component (of ``components``, in the order of ``KINDS``) whose
    source file is innermost in ``exc``'s traceback, or None."""
    import inspect

    from ..components.registry import KINDS, load
    files = {}
    for kind, reference in zip(KINDS, components):
        source = inspect.getsourcefile(load(reference, kind))
        if source:
            files.setdefault(str(Path(source).resolve()), kind)
    for frame in reversed(traceback.extract_tb(exc.__traceback__)):
        kind = files.get(str(Path(frame.filename).resolve()))
        if kind:
            return kind
    return None


def component_error(components, time, exc):
    """The :class:`ComponentError` of ``exc``, raised by the law of one of ``components``
    (in the order of ``KINDS``) called from Python at ``time``."""
    from ..components.registry import KINDS
    kind = blame(components, exc)
    reference = dict(zip(KINDS, components))[kind] if kind else "(unknown)"
    return ComponentError(NAMES[kind] if kind else "component", reference, time, exc,
                          user_frames(exc))


def library_file(filename):
    """True for a file of fwmav, of an installed package or of Python itself."""
    path = Path(filename).resolve()
    roots = {sysconfig.get_paths()[k] for k in ("stdlib", "purelib", "platlib")}
    return (not path.exists() or path.is_relative_to(_PACKAGE)
            or any(path.is_relative_to(Path(r).resolve()) for r in roots))


def user_frames(exc):
    """The frames of ``exc``'s traceback in the user's own files, as traceback text (the
    innermost frame if none is)."""
    frames = traceback.extract_tb(exc.__traceback__)
    mine = [f for f in frames if not library_file(f.filename)] or frames[-1:]
    return "".join(traceback.format_list(mine)).rstrip()


__all__ = ["LOOP", "CONTROL", "SENSE", "HELD", "PLANT", "OUTPUTS", "record", "clear",
           "failure", "note_non_finite", "suspect", "blame", "component_error",
           "call_python", "user_frames", "NAMES"]
