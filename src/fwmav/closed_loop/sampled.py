"""Sampled-data control: the controller acts at a fixed rate, the plant runs in between.

At each sample instant ``t_k = k T`` the controller of :mod:`.control` reads a
measurement of the plant state — the state of ``d`` samples earlier (sensor delay)
plus seeded white noise — computes the command and the rates of its own states
(observers, RBF weights, high-gain observer), and

- the command is held (zero-order hold) until ``t_{k+1}``, while the plant and its
  actuators are integrated in continuous time (:data:`.dynamics.rhs_held`, adaptive
  Dormand–Prince, :mod:`fwmav.engine.explicit`);
- the controller states advance by one forward-Euler step, ``x_c ← x_c + T ẋ_c``, the
  discretisation an embedded implementation of the paper's observers would run.

The output-feedback controller still receives the (measured) angles only.
"""
import numpy as np
from numba import njit

from ..engine.explicit import dopri5_interval
from ..engine.integrate import GUARD_BASE, SUCCESS
from .control import control
from .dynamics import CONTROLLER_DIVERGED, plant
from .layout import OBS_T, P_HOLD, PLANT_SIZE


@njit(cache=True)
def run_sampled(kind, rhs_held, guard, x0, p, period, n_samples, per_output, noise, delay,
                controller_end, rtol, atol, max_steps):
    """Simulate ``n_samples`` sample periods; record every ``per_output``-th sample.

    Parameters
    ----------
    kind : int
        Attitude controller (:mod:`.layout`).
    rhs_held, guard : cfunc
        :data:`.dynamics.rhs_held` and :data:`.dynamics.guard` (passed in, so that this
        function can be cached by numba).
    x0 : ndarray (n,)
        Initial closed-loop state.
    p : ndarray
        Parameters; its hold entries ``p[P_HOLD:P_HOLD+6]`` are overwritten.
    period : float
        Sample period ``T``, s.
    n_samples, per_output : int
        Number of periods; samples per recorded output (``n_samples % per_output == 0``).
    noise : ndarray (n_samples + 1, 12)
        Measurement noise added at each sample (angles, rates, position, velocity).
    delay : int
        Sensor delay in samples.
    controller_end : int
        End of the controller states ``x[OBS_T:controller_end]``.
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
    dx = np.zeros(n)
    scratch = np.zeros(n)
    h = 0.0
    for k in range(n_samples + 1):
        t = k * period
        history[k % (delay + 1)] = x[:PLANT_SIZE]
        y = (history[(k - delay) % (delay + 1)] if k >= delay else x0[:PLANT_SIZE]) + noise[k]
        dx[:] = 0.0
        u_cmd, d_hat = control(kind, t, y, x, p, dx)
        if k % per_output == 0:
            j = k // per_output
            X[j] = x
            U_cmd[j] = u_cmd
            U[j], D[j] = plant(t, x, u_cmd, p, scratch)
            D_hat[j] = d_hat
        if k == n_samples:
            break
        p[P_HOLD:P_HOLD + 6] = u_cmd
        status, t_reached, h = dopri5_interval(rhs_held, x, t, t + period, p, rtol, atol, h,
                                               max_steps, stats)
        if status != SUCCESS:
            return X, U_cmd, U, D, D_hat, status, t_reached, stats
        for i in range(OBS_T, controller_end):
            x[i] += period * dx[i]
        g = guard(t + period, x, p)
        if g == 0 and not np.isfinite(x[OBS_T:controller_end]).all():
            g = CONTROLLER_DIVERGED
        if g != 0:
            return X, U_cmd, U, D, D_hat, GUARD_BASE + g, t + period, stats
    return X, U_cmd, U, D, D_hat, SUCCESS, n_samples * period, stats
