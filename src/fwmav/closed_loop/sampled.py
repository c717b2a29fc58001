"""Sampled-data control: the controller acts at a fixed rate, the plant runs in between.

At each sample instant ``t_k = k T`` the loop's controllers (:mod:`.compose`) read a
measurement of the plant state — the loop's sensor model (:mod:`fwmav.vehicle.sensors`)
on the state of ``d`` samples earlier (sensor delay), with seeded standard normal
draws — compute the command and the rates of its own states
(observers, RBF weights, high-gain observer), and

- the command is held (zero-order hold) until ``t_{k+1}``, while the plant and its
  actuators are integrated in continuous time (the loop's ``held_rhs``, adaptive
  Dormand–Prince, :mod:`fwmav.engine.explicit`);
- the controller states advance by one forward-Euler step, ``x_c ← x_c + T ẋ_c``, the
  discretisation an embedded implementation of the paper's observers would run.

The output-feedback controller still receives the (measured) angles only.

One sample is :func:`drive`: :func:`run_sampled` repeats it in compiled code, and a loop
driven from outside (the gymnasium environments, :mod:`fwmav.envs`) calls it from Python,
once per step, with the command of its plain-Python controllers.
"""
from collections import namedtuple

import numpy as np
from numba import njit

from ..disturbances import taylor_coefficients_into
from ..engine.common import GUARD_BASE, SUCCESS, copy_into
from ..engine.explicit import WORK_ROWS, dopri5_interval_work
from ..engine.steps import EPS
from ..errors import ComponentError
from .control import SIG_U_CMD, SIGNALS
from .dynamics import CONTROLLER_DIVERGED, record_plant_outputs, work_size
from .layout import (P_DISTURBANCE, P_EXTERNAL, P_GUSTS, P_HOLD, P_HOLD_EVERY, P_PLANT_BREAK,
                     P_PLANT_OUTPUTS,
                     P_TAYLOR, P_TAYLOR_EVERY, P_TAYLOR_ORDER, P_TAYLOR_T0, PLANT_SIZE,
                     gust_offset)


#: The arrays a sampled-data run carries from sample to sample: the state, the measurement
#: history and measurement, the controllers' rates, scratch, the signals, the step size
#: (one float), the integrator's counters, the recorded outputs and the held plant's own
#: scratch (its signals and work, :func:`fwmav.closed_loop.templates` ``held_rhs``).
Buffers = namedtuple("Buffers", "x history y dx scratch sig work step_work h stats X S next_out "
                                "rhs_work")


@njit(cache=True, error_model="numpy")
def run_sampled(control, sense, plant, rhs_held, guard, x0, p, period, n_samples, per_output,
                noise, delay, controller_end, rtol, atol, max_steps):
    """Simulate ``n_samples`` sample periods; record every ``per_output``-th sample.

    Parameters
    ----------
    control : cfunc
        The controllers of the loop on a measurement (``compose(...).control()``,
        signature :data:`.dynamics.CONTROL_SIGNATURE`).
    sense : cfunc
        The loop's sensors on the delayed plant state (``compose(...).sense()``,
        :data:`.dynamics.SENSE_SIGNATURE`).
    plant, rhs_held, guard : cfunc
        The loop's plant under the command in ``sig`` (for the recorded signals), its
        plant under the command held in ``p[P_HOLD:P_HOLD+6]`` (``f(t, x, p, dx, scratch)``,
        ``ẋ`` into ``dx``) and
        :data:`.dynamics.guard` (passed in, so that this function is compiled once for
        every loop and cached by numba).
    x0 : ndarray (n,)
        Initial closed-loop state.
    p : ndarray
        Parameters; its hold entries ``p[P_HOLD:P_HOLD+6]`` are overwritten at every
        ``p[P_HOLD_EVERY]``-th sample (1: every sample; the controllers run at every one),
        and so is
        the Taylor polynomial of the disturbance if ``p[P_TAYLOR_ORDER] >= 0`` (it is
        then re-expanded about every ``p[P_TAYLOR_EVERY]``-th sample instant, see
        :func:`fwmav.disturbances.taylor_span`).
    period : float
        Sample period ``T``, s.
    n_samples : int
        Number of periods.
    per_output : int or float
        Samples per recorded output: a whole number (outputs at samples), or not (outputs
        between samples too, the plant integrated up to each); ``n_samples / per_output``
        whole.
    noise : ndarray (n_samples + 1, 12)
        Standard normal draws handed to the sensors at each sample.
    delay : int
        Sensor delay in samples.
    controller_end : int
        End of the controller states ``x[PLANT_SIZE:controller_end]``.
    rtol, atol, max_steps
        Tolerances of the plant integration and the step budget per period.

    Returns
    -------
    X, S : ndarray
        States and signals (:data:`.control.SIGNALS`: held commands, applied inputs,
        disturbances, estimates, references) at the recorded samples (NaN after a stop);
        then ``status, t_stop, stats``.
    """
    b = _buffers(x0, p, n_samples, per_output, delay)
    compiled = np.empty(0)          # no outputs of plain-Python controllers to write
    for k in range(-1, n_samples):
        status, t_stop = drive(k, compiled, period, n_samples, per_output, x0, p, noise, delay,
                               control, sense, plant, rhs_held, guard, controller_end, rtol,
                               atol, max_steps, b)
        if status != SUCCESS:
            return b.X, b.S, status, t_stop, b.stats
    # the last sample: its controllers, for the recorded signals
    status, t_stop = _control_advance(n_samples, t_stop, period, n_samples, per_output, control,
                                      plant, rhs_held, guard, p, controller_end, rtol, atol,
                                      max_steps, b)
    return b.X, b.S, status, t_stop, b.stats


@njit(cache=True, error_model="numpy")
def _buffers(x0, p, n_samples, per_output, delay):
    """The state, the measurement history, the scratch and the recorded outputs of a run."""
    n = x0.size
    n_out = int(round(n_samples / per_output)) + 1
    return Buffers(x0.copy(), np.empty((delay + 1, PLANT_SIZE)), np.empty(PLANT_SIZE),
                   np.zeros(n), np.zeros(n), np.empty(SIGNALS), np.empty(work_size(p)),
                   np.empty((WORK_ROWS, n)), np.zeros(1), np.zeros(4, dtype=np.int64),
                   np.full((n_out, n), np.nan),
                   np.full((n_out, SIGNALS + int(p[P_PLANT_OUTPUTS + 1])), np.nan),
                   np.zeros(1, dtype=np.int64), np.empty(SIGNALS + work_size(p)))


@njit(cache=True, error_model="numpy", inline="always")
def _measure(k, period, x0, p, noise, delay, sense, b):
    """Start sample ``k``: the Taylor polynomial of the disturbance if due, and the
    measurement ``b.y`` (the sensors on the delayed state); clears the controllers' rates.
    Returns ``t_k``."""
    t = k * period
    order, every = int(p[P_TAYLOR_ORDER]), int(p[P_TAYLOR_EVERY])
    if order >= 0 and k % every == 0:   # the smooth disturbance over the next `every`
        p[P_TAYLOR_T0] = t              # periods as a polynomial about t
        taylor_coefficients_into(t, p, P_DISTURBANCE, gust_offset(p), int(p[P_GUSTS]), order,
                                 p[P_TAYLOR:P_TAYLOR + 6 * (order + 1)], b.work)
    copy_into(b.history[k % (delay + 1)], b.x[:PLANT_SIZE])
    measured = b.history[(k - delay) % (delay + 1)] if k >= delay else x0[:PLANT_SIZE]
    sense(t, measured, b.x, noise[k], p, b.y)
    b.dx[:] = 0.0
    return t


@njit(cache=True, error_model="numpy", inline="always")
def _held_plant(t, plant, p, b):
    """The plant at ``t`` under the held command (its signals into ``b.sig``, its scratch
    into ``b.work``)."""
    if int(p[P_HOLD_EVERY]) == 1:
        plant(t, b.x, p, b.scratch, b.sig, b.work)
    else:                   # the applied inputs are those of the held command
        commanded = b.sig[SIG_U_CMD:SIG_U_CMD + 6].copy()
        copy_into(b.sig[SIG_U_CMD:SIG_U_CMD + 6], p[P_HOLD:P_HOLD + 6])
        plant(t, b.x, p, b.scratch, b.sig, b.work)
        copy_into(b.sig[SIG_U_CMD:SIG_U_CMD + 6], commanded)


@njit(cache=True, error_model="numpy", inline="always")
def _integrate(t0, t1, plant, rhs_held, p, rtol, atol, max_steps, b):
    """The plant under the held command from ``t0`` to ``t1``, stopped at each instant its
    right-hand side jumps in between (the plant's ``next_break``, if it says), so that no
    step straddles a jump. Returns ``(status, t_reached)``."""
    start = t0
    if int(p[P_PLANT_BREAK + 1]) != 0:
        while True:
            inside = 16.0 * EPS * max(abs(start), abs(t1))
            _held_plant(start + inside, plant, p, b)
            jump = b.work[int(p[P_PLANT_BREAK])]
            if not (start + inside < jump < t1 - inside):
                break
            status, reached, b.h[0] = dopri5_interval_work(rhs_held, b.x, start, jump, p,
                                                           rtol, atol, b.h[0], max_steps,
                                                           b.stats, b.step_work, b.rhs_work)
            if status != SUCCESS:
                return status, reached
            start = jump
    status, reached, b.h[0] = dopri5_interval_work(rhs_held, b.x, start, t1, p, rtol, atol,
                                                   b.h[0], max_steps, b.stats, b.step_work,
                                                   b.rhs_work)
    return status, reached


@njit(cache=True, error_model="numpy", inline="always")
def _record(j, t, plant, p, b):
    """Record output ``j`` at ``t``: the state, the signals of the last sample (the applied
    inputs and the disturbance of the held command at ``t``) and the plant's outputs."""
    _held_plant(t, plant, p, b)
    copy_into(b.X[j], b.x)
    copy_into(b.S[j], b.sig)
    record_plant_outputs(p, b.work, b.S[j])


@njit(cache=True, error_model="numpy", inline="always")
def _advance(k, t, period, n_samples, per_output, plant, rhs_held, guard, p, controller_end,
             rtol, atol, max_steps, b):
    """End sample ``k`` once the controllers have written ``b.sig`` and ``b.dx``: take its
    command into the hold if due (every ``p[P_HOLD_EVERY]``-th sample), record the outputs
    due at it and within its period (``per_output`` samples apart, a whole number or not:
    the plant integrated up to each, the signals of this sample with the applied inputs of
    the held command there), hold the command over the period while the plant is
    integrated, advance the controllers' states by forward Euler, and check the guard.

    Returns ``(status, t_stop)``: ``SUCCESS`` to go on.
    """
    every = int(p[P_HOLD_EVERY])
    if k % every == 0:          # the plant takes a new command (every sample, or a wingbeat's)
        copy_into(p[P_HOLD:P_HOLD + 6], b.sig[SIG_U_CMD:SIG_U_CMD + 6])
    step = float(per_output)
    n_out = b.X.shape[0]
    j = b.next_out[0]
    if j < n_out and abs(j * step - k) <= 1e-9 * max(1.0, k):
        _record(j, t, plant, p, b)
        j += 1
    if k == n_samples:
        b.next_out[0] = j
        return SUCCESS, n_samples * period
    start = t
    while j < n_out and j * step < (k + 1) - 1e-9 * (k + 1):   # outputs within the period
        t_j = j * step * period
        status, t_reached = _integrate(start, t_j, plant, rhs_held, p, rtol, atol, max_steps,
                                       b)
        if status != SUCCESS:
            return status, t_reached
        _record(j, t_j, plant, p, b)
        start, j = t_j, j + 1
    b.next_out[0] = j
    status, t_reached = _integrate(start, t + period, plant, rhs_held, p, rtol, atol,
                                   max_steps, b)
    if status != SUCCESS:
        return status, t_reached
    diverged = False
    for i in range(PLANT_SIZE, controller_end):
        b.x[i] += period * b.dx[i]
        diverged |= not np.isfinite(b.x[i])
    g = guard(t + period, b.x, p)
    if g == 0 and diverged:
        g = CONTROLLER_DIVERGED
    if g != 0:
        return GUARD_BASE + g, t + period
    return SUCCESS, t + period


def run_sampled_python(controllers, control, sense, plant, rhs_held, guard, x0, p, period,
                       n_samples, per_output, noise, delay, controller_end, rtol, atol,
                       max_steps):
    """:func:`run_sampled` with controllers written in plain Python, called once per sample.

    ``controllers``: ``(update, views, axis, external)`` of each plain-Python controller:
    its ``update``, its keyword arguments (:func:`fwmav.components.base.views` of this
    run's state, rates, parameters and scratch), the first axis of its reference (0:
    attitude, 3: position) and where its outputs go in ``p[P_EXTERNAL:]``. The loop's
    ``control`` then reads them there; every other step is the compiled one. A law that
    fails raises :class:`~fwmav.errors.ComponentError`, with the run up to that sample as
    its ``partial``: ``(X, S, t, stats)``.
    """
    b = _buffers(x0, p, n_samples, per_output, delay)
    bound = [(update, build(b), axis, at) for update, build, axis, at in controllers]
    measure, control_advance = _measure, _control_advance
    for k in range(n_samples + 1):
        args = (k, period, x0, p, noise, delay, sense, b)
        t = measure(*args)
        try:
            python_outputs(bound, t, b.y, p)
        except ComponentError as exc:       # the law failed: the run so far goes with it
            exc.partial = (b.X, b.S, t, b.stats)
            raise
        more = (k, t, period, n_samples, per_output, control, plant, rhs_held, guard, p,
                controller_end, rtol, atol, max_steps, b)
        status, t_stop = control_advance(*more)
        if k == 0:
            # Called from Python each sample, a compiled function types its arguments
            # first, which for the loop's compiled functions costs more than the call;
            # after the first sample the compiled versions are called directly.
            measure, control_advance = _entry(_measure, args), _entry(_control_advance, more)
        if status != SUCCESS or k == n_samples:
            return b.X, b.S, status, t_stop, b.stats
    return b.X, b.S, SUCCESS, n_samples * period, b.stats


@njit(cache=True, error_model="numpy")
def _control_advance(k, t, period, n_samples, per_output, control, plant, rhs_held, guard, p,
                     controller_end, rtol, atol, max_steps, b):
    """The loop's controllers (reading the plain-Python ones' outputs in ``p``), then
    :func:`_advance`."""
    control(t, b.y, b.x, p, b.dx, b.sig, b.work)
    return _advance(k, t, period, n_samples, per_output, plant, rhs_held, guard, p,
                    controller_end, rtol, atol, max_steps, b)


def _entry(dispatcher, args):
    """The compiled version of ``dispatcher`` for ``args``, to be called without typing its
    arguments again (the dispatcher itself if it cannot be found)."""
    from numba import typeof
    compiled = dispatcher.overloads.get(tuple(typeof(a) for a in args))
    return compiled.entry_point if compiled is not None else dispatcher


def python_outputs(bound, t, y, p):
    """Call each plain-Python controller ``(update, kwargs, axis, at)`` on the measurement
    ``y`` and write its outputs into ``p[P_EXTERNAL + at:]`` (where the loop reads them)."""
    from ..references import sinusoid_axes
    from .layout import P_REFERENCE
    q = y[0:3]
    trig = (np.sin(q[0]), np.cos(q[0]), np.sin(q[1]), np.cos(q[1]), np.sin(q[2]), np.cos(q[2]))
    for update, kwargs, axis, at in bound:
        out, d_hat = update(t, y, trig, sinusoid_axes(t, p, P_REFERENCE, axis), **kwargs)
        p[P_EXTERNAL + at:P_EXTERNAL + at + 3] = out
        p[P_EXTERNAL + at + 3:P_EXTERNAL + at + 6] = d_hat


# ---- one sample: what run_sampled repeats, and fwmav.envs calls from Python -------------

@njit(cache=True, error_model="numpy")
def drive(k, command, period, n_samples, per_output, x0, p, noise, delay, control, sense,
          plant, rhs_held, guard, controller_end, rtol, atol, max_steps, b):
    """One sample of the loop: ``k = -1`` starts the run, the measurement of sample 0 into
    ``b.y``; ``0 <= k < n_samples`` ends sample ``k`` — the controllers, the record if due,
    the command held over the period while the plant is integrated (:func:`_control_advance`)
    — and starts sample ``k + 1``: its measurement into ``b.y``.

    ``command`` (6: torques, then forces), if not empty, is first written into
    ``p[P_EXTERNAL:]`` as the outputs of the loop's plain-Python controllers, where the loop
    reads them: a loop driven from outside (:mod:`fwmav.envs`).

    Returns ``(status, t)``: ``SUCCESS`` and the time of the new sample, or why and when the
    run stopped.
    """
    if k >= 0:
        if command.size == 6:
            for i in range(3):
                p[P_EXTERNAL + i] = command[i]
                p[P_EXTERNAL + 6 + i] = command[3 + i]
        status, t_stop = _control_advance(k, k * period, period, n_samples, per_output, control,
                                          plant, rhs_held, guard, p, controller_end, rtol, atol,
                                          max_steps, b)
        if status != SUCCESS:
            return status, t_stop
    return SUCCESS, _measure(k + 1, period, x0, p, noise, delay, sense, b)
