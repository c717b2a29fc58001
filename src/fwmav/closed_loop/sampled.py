"""Sampled-data control: the controller acts at a fixed rate, the plant runs in between.

At each sample instant ``t_k = k T`` the loop's controllers (:mod:`.compose`) read a
measurement of the plant state — the state of ``d`` samples earlier (sensor delay)
plus seeded white noise — computes the command and the rates of its own states
(observers, RBF weights, high-gain observer), and

- the command is held (zero-order hold) until ``t_{k+1}``, while the plant and its
  actuators are integrated in continuous time (the loop's ``held_rhs``, adaptive
  Dormand–Prince, :mod:`fwmav.engine.explicit`);
- the controller states advance by one forward-Euler step, ``x_c ← x_c + T ẋ_c``, the
  discretisation an embedded implementation of the paper's observers would run.

The output-feedback controller still receives the (measured) angles only.
"""
import numpy as np
from numba import njit

from ..disturbances import taylor_coefficients_into
from ..engine.common import GUARD_BASE, SUCCESS
from ..engine.explicit import WORK_ROWS, dopri5_interval_work
from .control import SIG_D, SIG_D_HAT, SIG_U, SIG_U_CMD, SIGNALS
from .dynamics import CONTROLLER_DIVERGED, work_size
from .layout import (P_DISTURBANCE, P_GUSTS, P_HOLD, P_TAYLOR, P_TAYLOR_EVERY, P_TAYLOR_ORDER,
                     P_TAYLOR_T0, PLANT_SIZE, gust_offset)


@njit(cache=True, error_model="numpy")
def run_sampled(control, plant, rhs_held, guard, x0, p, period, n_samples, per_output, noise,
                delay, controller_end, rtol, atol, max_steps):
    """Simulate ``n_samples`` sample periods; record every ``per_output``-th sample.

    Parameters
    ----------
    control : cfunc
        The controllers of the loop on a measurement (``compose(...).control()``,
        signature :data:`.dynamics.CONTROL_SIGNATURE`).
    plant, rhs_held, guard : cfunc
        The loop's plant under the command in ``sig`` (for the recorded signals), its
        plant under the command held in ``p[P_HOLD:P_HOLD+6]`` (``f(t, x, p) -> ẋ``) and
        :data:`.dynamics.guard` (passed in, so that this function is compiled once for
        every loop and cached by numba).
    x0 : ndarray (n,)
        Initial closed-loop state.
    p : ndarray
        Parameters; its hold entries ``p[P_HOLD:P_HOLD+6]`` are overwritten, and so is
        the Taylor polynomial of the disturbance if ``p[P_TAYLOR_ORDER] >= 0`` (it is
        then re-expanded about every ``p[P_TAYLOR_EVERY]``-th sample instant, see
        :func:`fwmav.disturbances.taylor_span`).
    period : float
        Sample period ``T``, s.
    n_samples, per_output : int
        Number of periods; samples per recorded output (``n_samples % per_output == 0``).
    noise : ndarray (n_samples + 1, 12)
        Measurement noise added at each sample (angles, rates, position, velocity).
    delay : int
        Sensor delay in samples.
    controller_end : int
        End of the controller states ``x[PLANT_SIZE:controller_end]``.
    rtol, atol, max_steps
        Tolerances of the plant integration and the step budget per period.

    Returns
    -------
    X, U_cmd, U, D, D_hat : ndarray
        States, held commands, applied inputs, disturbances and estimates at the
        recorded samples (NaN after a stop); then ``status, t_stop, stats``.
    """
    n = x0.size
    n_out = n_samples // per_output + 1
    X = np.full((n_out, n), np.nan)
    U_cmd = np.full((n_out, 6), np.nan)
    U = np.full((n_out, 6), np.nan)
    D = np.full((n_out, 6), np.nan)
    D_hat = np.full((n_out, 6), np.nan)
    stats = np.zeros(4, dtype=np.int64)
    x = x0.copy()
    history = np.empty((delay + 1, PLANT_SIZE))
    y = np.empty(PLANT_SIZE)
    dx = np.zeros(n)
    scratch = np.zeros(n)
    sig = np.empty(SIGNALS)
    work = np.empty(work_size(p))
    step_work = np.empty((WORK_ROWS, n))
    h = 0.0
    order = int(p[P_TAYLOR_ORDER])
    every = int(p[P_TAYLOR_EVERY])
    n_gusts = int(p[P_GUSTS])
    for k in range(n_samples + 1):
        t = k * period
        if order >= 0 and k % every == 0:   # the smooth disturbance over the next
            # `every` periods as a polynomial about t
            p[P_TAYLOR_T0] = t
            taylor_coefficients_into(t, p, P_DISTURBANCE, gust_offset(p), n_gusts, order,
                                     p[P_TAYLOR:P_TAYLOR + 6 * (order + 1)], work)
        history[k % (delay + 1)] = x[:PLANT_SIZE]
        measured = history[(k - delay) % (delay + 1)] if k >= delay else x0[:PLANT_SIZE]
        for i in range(PLANT_SIZE):
            y[i] = measured[i] + noise[k, i]
        dx[:] = 0.0
        control(t, y, x, p, dx, sig, work)
        if k % per_output == 0:
            j = k // per_output
            plant(t, x, p, scratch, sig, work)
            X[j] = x
            U_cmd[j] = sig[SIG_U_CMD:SIG_U_CMD + 6]
            U[j] = sig[SIG_U:SIG_U + 6]
            D[j] = sig[SIG_D:SIG_D + 6]
            D_hat[j] = sig[SIG_D_HAT:SIG_D_HAT + 6]
        if k == n_samples:
            break
        p[P_HOLD:P_HOLD + 6] = sig[SIG_U_CMD:SIG_U_CMD + 6]
        status, t_reached, h = dopri5_interval_work(rhs_held, x, t, t + period, p, rtol, atol, h,
                                                    max_steps, stats, step_work)
        if status != SUCCESS:
            return X, U_cmd, U, D, D_hat, status, t_reached, stats
        diverged = False
        for i in range(PLANT_SIZE, controller_end):
            x[i] += period * dx[i]
            diverged |= not np.isfinite(x[i])
        g = guard(t + period, x, p)
        if g == 0 and diverged:
            g = CONTROLLER_DIVERGED
        if g != 0:
            return X, U_cmd, U, D, D_hat, GUARD_BASE + g, t + period, stats
    return X, U_cmd, U, D, D_hat, SUCCESS, n_samples * period, stats
