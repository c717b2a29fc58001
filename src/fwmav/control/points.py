"""A composed loop as a function of time, state and input: ``(ẋ, y) = f(t, x, u)``.

Everything here evaluates the loop that fwmav composes and compiles for a scenario's
components (:mod:`fwmav.closed_loop.compose`), so a user's component is evaluated exactly
as a built-in. Two functions of a loop are used, both the compiled ones a run already
uses (numba caches them per composition):

- the **closed loop**, ``evaluate()``: the controllers on the true state, then the vehicle
  (the continuous-time loop of ``fwmav simulate``);
- the **vehicle**, ``plant()``: the actuators, the plant's wrench, the rigid body (4)–(5),
  (62)–(63) and the disturbance model under a command, without the controllers.

Inputs enter where the loop's own signals enter: a **disturbance** input ``d_*`` is added
to the offset of the scenario's disturbance (80), so it reaches the body exactly as (80)
does (torques in (3), inertial forces in (61)); a **reference** input ``*_ref`` is added to
the offset of the reference (78)–(79); a **command** ``u_*`` (vehicle only) is the command
the actuators receive. Outputs are the signals of the time series, by their column names.
"""
from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from ..closed_loop.control import SIG_D, SIG_D_HAT, SIG_REF, SIG_U, SIG_U_CMD, SIGNALS
from ..closed_loop.dynamics import work_size
from ..closed_loop.layout import P_DISTURBANCE, P_REFERENCE, PLANT_SIZE, Q, QT
from ..components.base import is_compiled
from ..components.registry import load
from ..engine.result import AXES
from ..errors import ConfigError
from ..interrupt import compiled_code
from ..references import sinusoid
from ..scenarios.realism import DisturbanceExtras

#: Where each axis of roll … z sits in the plant state: the angles and the position.
POSE = (Q, Q + 1, Q + 2, QT, QT + 1, QT + 2)
_OFFSET_ROW = 18            # the offsets are row 3 of the (4, 6) sinusoid tables

#: The inputs: disturbances and reference steps are added to entries of p, commands are
#: written into the signals before the vehicle is evaluated (:func:`_inputs`).
DISTURBANCE_INPUTS = tuple(f"d_{a}" for a in AXES)
REFERENCE_INPUTS = tuple(f"{a}_ref" for a in AXES)
COMMAND_INPUTS = tuple(f"u_{a}" for a in AXES)
#: The signals of an evaluation by their time-series names: name -> offset in sig.
_SIGNALS = {**{f"u_{a}": SIG_U_CMD + j for j, a in enumerate(AXES)},
            **{f"u_applied_{a}": SIG_U + j for j, a in enumerate(AXES)},
            **{f"d_{a}": SIG_D + j for j, a in enumerate(AXES)},
            **{f"d_hat_{a}": SIG_D_HAT + j for j, a in enumerate(AXES)}}
#: What the vehicle alone (no controllers) writes.
_VEHICLE_SIGNALS = tuple(n for n in _SIGNALS if n.startswith(("u_applied_", "d_"))
                         and not n.startswith("d_hat_"))


@njit(cache=True, error_model="numpy")
def evaluate_points(function, t, x_base, p, x_index, states, inputs, u_p, u_sig, y_x, y_sig,
                    y_sign):
    """The loop ``function`` (a composed loop's ``evaluate()`` or ``plant()``) at each row
    of ``states`` (k, nx) and ``inputs`` (k, nu): ``(ẋ (k, nx), y (k, ny))``.

    The system's states are the entries ``x_index`` of the loop state (the others stay at
    ``x_base``). Input ``j`` is added to ``p[u_p[j]]`` (``u_p[j] >= 0``) or written to
    ``sig[u_sig[j]]`` before the call. Output ``i`` is ``x[y_x[i]]`` (``y_x[i] >= 0``) plus
    ``y_sign[i] · sig[y_sig[i]]`` (``y_sig[i] >= 0``).
    """
    k, nx, nu, ny = states.shape[0], x_index.size, inputs.shape[1], y_x.size
    dxs, ys = np.empty((k, nx)), np.empty((k, ny))
    x, q, dx = x_base.copy(), p.copy(), np.zeros(x_base.size)
    sig, work = np.zeros(SIGNALS), np.empty(work_size(p))
    for r in range(k):
        for j in range(nx):
            x[x_index[j]] = states[r, j]
        sig[:] = 0.0
        for j in range(nu):
            if u_p[j] >= 0:
                q[u_p[j]] = p[u_p[j]] + inputs[r, j]
            if u_sig[j] >= 0:
                sig[u_sig[j]] = inputs[r, j]
        dx[:] = 0.0
        function(t, x, q, dx, sig, work)
        for j in range(nx):
            dxs[r, j] = dx[x_index[j]]
        for i in range(ny):
            v = x[y_x[i]] if y_x[i] >= 0 else 0.0
            if y_sig[i] >= 0:
                v += y_sign[i] * sig[y_sig[i]]
            ys[r, i] = v
    return dxs, ys


@dataclass(frozen=True)
class LoopFunction:
    """``(ẋ, y) = f(t, x, u)`` of a composed loop, with named states, inputs and outputs.

    ``run`` is the :class:`~fwmav.closed_loop.build.Run` whose parameters ``p`` are used;
    ``kind`` is ``"closed-loop"`` or ``"vehicle"``; ``x0`` the run's initial state of
    the system's states. Call it with one point (vectors) or many (rows).
    """
    run: object
    kind: str
    state_names: tuple
    input_names: tuple
    output_names: tuple
    x0: np.ndarray
    _function: object
    _x_base: np.ndarray
    _x_index: np.ndarray
    _u_p: np.ndarray
    _u_sig: np.ndarray
    _y: tuple

    def __call__(self, t, x, u):
        """``(ẋ, y)`` at one point: ``x`` (nx,), ``u`` (nu,)."""
        dx, y = self.batch(t, np.asarray(x, float)[None, :], np.asarray(u, float)[None, :])
        return dx[0], y[0]

    def batch(self, t, states, inputs):
        """``(ẋ, y)`` at many points, one a row: ``states`` (k, nx), ``inputs`` (k, nu)."""
        with compiled_code():
            return evaluate_points(self._function, float(t), self._x_base, self.run.p,
                                   self._x_index, np.ascontiguousarray(states, dtype=float),
                                   np.ascontiguousarray(inputs, dtype=float), self._u_p,
                                   self._u_sig, *self._y)


def _require_compiled(scenario):
    python = [load(r, k).__name__ for r, k in zip(scenario.components[:2],
                                                   ("attitude", "position"))
              if not is_compiled(load(r, k))]
    if python:
        raise ConfigError(f"{scenario.name}: {', '.join(python)} is plain Python: the "
                          f"continuous-time loop that is linearised cannot call it (decorate "
                          f"its update with @fwmav.components.compiled; docs/extending.md)")


def frozen_scenario(scenario, at):
    """``scenario`` held at one point, without its signals of time.

    ``at="hover"``: the reference at its offsets (the constant part of (78)–(79));
    ``at=t`` (s): the reference's value at ``t``. Rates and accelerations of the reference
    are zero; the disturbance (80), its steps and gusts are removed (the disturbance
    inputs ``d_*`` are then the whole exogenous disturbance; a disturbance *model* of the
    state, e.g. drag, stays: it is part of the vehicle). The initial plant state is the
    held point at rest, so that the components' initial states start there.
    """
    table = np.asarray(scenario.reference, float)
    if isinstance(at, str) and at == "hover":
        value = table[3].copy()
    elif isinstance(at, (int, float, np.floating)) and not isinstance(at, bool) \
            and np.isfinite(at):
        value = sinusoid(float(at), table)[0]
    else:
        raise ConfigError(f"at must be 'hover' or a finite time on the reference (s), "
                          f"got {at!r}")
    reference = np.zeros((4, 6))
    reference[1], reference[3] = table[1], value
    initial = np.concatenate([value[:3], np.zeros(3), value[3:], np.zeros(3)])
    return replace(scenario, reference=reference, disturbance=np.zeros((4, 6)),
                   disturbance_extras=DisturbanceExtras(), initial=initial)


def _outputs(names, run, allowed):
    """``(y_x, y_sig, y_sign)`` of the output ``names`` (time-series columns)."""
    index = {n: i for i, n in enumerate(run.state_names)}
    y_x, y_sig, y_sign = [], [], []
    for name in names:
        if name in index:
            at = (index[name], -1, 0.0)
        elif name in allowed and name.startswith("e_"):
            at = (POSE[AXES.index(name[2:])], SIG_REF + AXES.index(name[2:]), -1.0)
        elif name in allowed and name.endswith("_ref"):
            at = (-1, SIG_REF + AXES.index(name[:-4]), 1.0)
        elif name in allowed:
            at = (-1, _SIGNALS[name], 1.0)
        else:
            raise ConfigError(f"no output {name!r}: the outputs are the states "
                              f"({', '.join(run.state_names[:3])}, …) and "
                              f"{', '.join(allowed)}")
        for column, value in zip((y_x, y_sig, y_sign), at):
            column.append(value)
    return (np.array(y_x, dtype=np.int64), np.array(y_sig, dtype=np.int64),
            np.array(y_sign, dtype=float))


def _inputs(names):
    """``(u_p, u_sig)`` of the input ``names`` (see :func:`evaluate_points`)."""
    u_p, u_sig = [], []
    for name in names:
        if name in DISTURBANCE_INPUTS:
            u_p.append(P_DISTURBANCE + _OFFSET_ROW + DISTURBANCE_INPUTS.index(name))
            u_sig.append(-1)
        elif name in REFERENCE_INPUTS:
            u_p.append(P_REFERENCE + _OFFSET_ROW + REFERENCE_INPUTS.index(name))
            u_sig.append(-1)
        else:
            u_p.append(-1)
            u_sig.append(SIG_U_CMD + COMMAND_INPUTS.index(name))
    return np.array(u_p, dtype=np.int64), np.array(u_sig, dtype=np.int64)


CLOSED_LOOP_OUTPUTS = tuple(f"e_{a}" for a in AXES) + COMMAND_INPUTS
CLOSED_LOOP_INPUTS = DISTURBANCE_INPUTS + REFERENCE_INPUTS


def closed_loop_function(scenario, vehicle, outputs=CLOSED_LOOP_OUTPUTS):
    """:class:`LoopFunction` of the continuous-time closed loop of ``scenario`` on ``vehicle``.

    States: every state of the run but the sensors', by its recorded name (``roll`` …
    ``vz``, then ``position.observer[0]``, ``attitude.weights[17]``, …). Inputs: the disturbance
    ``d_roll`` … ``d_z`` and the reference ``roll_ref`` … ``z_ref``, each added to the
    scenario's. Outputs: ``outputs``, names of the time series (states, ``e_*``, ``u_*``,
    ``u_applied_*``, ``d_*``, ``d_hat_*``, ``*_ref``).
    """
    from ..closed_loop.build import build_run
    _require_compiled(scenario)
    run = build_run(scenario, vehicle)
    allowed = tuple(f"{a}_ref" for a in AXES) + tuple(f"e_{a}" for a in AXES) + tuple(_SIGNALS)
    u_p, u_sig = _inputs(CLOSED_LOOP_INPUTS)
    index = _states(run, ("sensor.",))
    return LoopFunction(run, "closed-loop", tuple(run.state_names[i] for i in index),
                        CLOSED_LOOP_INPUTS, tuple(outputs), run.x0[index].copy(),
                        run.loop.evaluate(), run.x0.copy(), index, u_p, u_sig,
                        _outputs(outputs, run, allowed))


def _states(run, without):
    """Indices of the run's states but those whose names start with ``without``. The
    sensors' states (an averaging sensor's integrals) are never among a system's: the
    continuous-time loop gives the controllers the true state, so they feed nothing back."""
    return np.array([i for i, n in enumerate(run.state_names)
                     if i < PLANT_SIZE or not n.startswith(without)], dtype=np.int64)


def vehicle_function(scenario, vehicle, outputs=None):
    """:class:`LoopFunction` of the vehicle of ``scenario`` (its actuators, plant and
    disturbance model) on ``vehicle``, under commands, without the controllers.

    States: the rigid body's 12 (``roll`` … ``vz``) and those of the actuators, the plant
    and the disturbance model. Inputs: the commands ``u_roll`` … ``u_z`` (torques N m, body
    forces N), then the disturbance ``d_roll`` … ``d_z``. Outputs: ``outputs`` (default:
    the states), also ``u_applied_*`` and ``d_*``.
    """
    from ..closed_loop.build import build_run
    run = build_run(scenario, vehicle)
    index = _states(run, ("position.", "attitude.", "sensor."))
    names = tuple(run.state_names[i] for i in index)
    inputs = COMMAND_INPUTS + DISTURBANCE_INPUTS
    u_p, u_sig = _inputs(inputs)
    outputs = names if outputs is None else tuple(outputs)
    return LoopFunction(run, "vehicle", names, inputs, outputs, run.x0[index].copy(),
                        run.loop.plant(), run.x0.copy(), index, u_p, u_sig,
                        _outputs(outputs, run, _VEHICLE_SIGNALS))


__all__ = ["LoopFunction", "closed_loop_function", "vehicle_function", "frozen_scenario",
           "evaluate_points", "CLOSED_LOOP_INPUTS", "CLOSED_LOOP_OUTPUTS", "COMMAND_INPUTS",
           "DISTURBANCE_INPUTS", "REFERENCE_INPUTS"]
