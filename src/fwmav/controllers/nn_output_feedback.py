"""Output-feedback RBF neural-network attitude control, eqs. (42)–(51).

Only the Euler angles ``x_r1`` are measured. The high-gain observer (42)–(43)
estimates the rates ``x̂_r2 = π_2/ε``; the law is that of the full-state
controller with ``x_r2`` replaced by ``x̂_r2``:

    ê_r2 = x̂_r2 − α_r1                                                    (after 43)
    u_r2 = −e_r1 − K_2 ê_r2 − D̂_r + C_0(x_r1, x̂_r2) α_r1 + Ŵᵀ S(Ẑ)       (46)
    dŴ_i/dt = −Γ_i [S_i(Ẑ) ê_r2i + σ_i Ŵ_i]                               (47)
    dê_r3/dt = −K M_0⁻¹ (u_r2 − C_0(x_r1, x̂_r2) x̂_r2 + D̂_r),  D̂_r = ê_r3 + K ê_r2   (50)

:func:`nn_output_feedback_attitude` has no argument through which the true rates
could reach it: the closed loop passes it the angles and its own states only.
"""
import numpy as np
from numba import njit

from ..errors import ConfigError
from ..observers.high_gain import high_gain_observer_rate_t
from ..vehicle.kinematics import euler_trig
from .nn_full_state import nn_attitude_law_t
from ..linalg3 import rows


@njit(cache=True, error_model="numpy", inline="always")
def nn_output_feedback_attitude_t(x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, trig, inertia0, k1,
                                  k2, k_obs, centres, width, gamma, sigma, epsilon, lam,
                                  e1_weight, dw, s):
    """:func:`nn_output_feedback_attitude` on tuples: ``(u, dz, d_hat, dpi1, dxhat2)``.

    Writes ``dŴ/dt`` into ``dw``; arguments as in
    :func:`fwmav.controllers.nn_full_state.nn_attitude_law_t`.
    """
    u, dz, d_hat = nn_attitude_law_t(x1, xhat2, x1d, dx1d, ddx1d, z, w, trig, inertia0, k1, k2,
                                     k_obs, centres, width, gamma, sigma, e1_weight, dw, s)
    dpi1, dxhat2 = high_gain_observer_rate_t(pi1, xhat2, x1, epsilon, lam)   # (42)-(43)
    return u, dz, d_hat, dpi1, dxhat2


@njit(cache=True, error_model="numpy")
def nn_output_feedback_attitude(x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, inertia0, k1, k2,
                                k_obs, centres, width, gamma, sigma, epsilon, lam, e1_weight):
    """Torque (46), adaptive law (47), observer (50) and high-gain observer (42)–(43).

    Parameters
    ----------
    x1 : ndarray (3,)
        Measured Euler angles (the only measurement), rad.
    pi1, xhat2 : ndarray (3,)
        High-gain observer state ``(π_1, x̂_r2)``.
    epsilon, lam : float
        ``ε`` (s) and ``λ̄_1`` of (42)–(43).
    Other parameters as in :func:`fwmav.controllers.nn_full_state.nn_attitude_law`.

    Returns
    -------
    u, dz, dw, d_hat, dpi1, dxhat2
    """
    dw = np.empty_like(w)
    u, dz, d_hat, dpi1, dxhat2 = nn_output_feedback_attitude_t(
        x1, x1d, dx1d, ddx1d, z, pi1, xhat2, w, euler_trig(x1), rows(inertia0), rows(k1),
        rows(k2), rows(k_obs), centres, width, gamma, sigma, epsilon, lam, rows(e1_weight), dw,
        np.empty(centres.shape[0]))
    return np.array(u), np.array(dz), dw, np.array(d_hat), np.array(dpi1), np.array(dxhat2)


# ---- the component: (46), (47), (50) with (42)-(43) ("nn-output-feedback") -------------

from ..components import AttitudeController, Param, State, compiled  # noqa: E402
from ..linalg3 import load3, store3  # noqa: E402
from ..schema import scenario as _schema  # noqa: E402
from .model_based import observer_initial  # noqa: E402
from .nn_full_state import NN_PARAMETERS, WEIGHTS, nn_dims, nn_values  # noqa: E402


@compiled
def nn_output_feedback_update(t, y, trig, ref, observer, observer_rate, pi1, pi1_rate,
                              rate_estimate, rate_estimate_rate, weights, weights_rate,
                              inertia0, K1, K2, observer_gain, e1_weight, centres, width,
                              gamma, sigma, epsilon, lambda1, basis):
    """(46), (47), (50) with the high-gain observer (42)-(43): it reads the measured
    angles ``y[0:3]`` (and their sines and cosines), never the rates ``y[3:6]``."""
    qd, dqd, ddqd = ref
    torque, dz, d_hat, dpi1, dxhat2 = nn_output_feedback_attitude_t(
        load3(y, 0), qd, dqd, ddqd, load3(observer), load3(pi1), load3(rate_estimate),
        weights, trig, rows(inertia0), rows(K1), rows(K2), rows(observer_gain), centres,
        width, load3(gamma), load3(sigma), epsilon, lambda1, rows(e1_weight), weights_rate,
        basis)
    store3(observer_rate, dz)
    store3(pi1_rate, dpi1)
    store3(rate_estimate_rate, dxhat2)
    return torque, d_hat


class NNOutputFeedback(AttitudeController):
    """Output-feedback RBF neural-network attitude control (46), (47), (50) with the
    high-gain observer (42)-(43)."""
    name = "nn-output-feedback"
    equation = "(46)"
    Table = _schema.NNOutputFeedback
    states = {"observer": State(3, "disturbance observer state ê_r3 of (50)"),
              "pi1": State(3, "high-gain observer state π_1 of (42)", "rad"),
              "rate_estimate": State(3, "high-gain observer's rate estimate x̂_r2 of (43)",
                                     "rad/s"),
              "weights": WEIGHTS}
    parameters = {**NN_PARAMETERS,
                  "epsilon": Param((), "ε of the high-gain observer (42)-(43)", "s"),
                  "lambda1": Param((), "λ̄_1 of the high-gain observer")}
    scratch = {"basis": Param(("nodes",), "the RBF basis S(Z)")}
    update = nn_output_feedback_update
    dims = staticmethod(nn_dims)

    @classmethod
    def values(cls, table, context):
        from ..scenarios.controller_model import high_gain_epsilon
        values = nn_values(table, context)
        values.update(epsilon=high_gain_epsilon(context.scenario, context.vehicle),
                      lambda1=float(table.high_gain_observer.lambda_))
        rate = context.scenario.sample_rate
        if rate is not None and values["epsilon"] <= 0.5 / rate:
            # One forward-Euler step of (42)-(43) has the double eigenvalue 1 - T/ε
            # (docs/paper-notes.md, "ε at 34 Hz"): it grows for ε <= T/2.
            raise ConfigError(
                f"{context.scenario.name}: the high-gain observer's epsilon "
                f"{values['epsilon']:.3g} s is at most half the sample period "
                f"({0.5 / rate:.3g} s at {rate:g} Hz), where its forward-Euler step grows "
                f"without bound; set [attitude.high_gain_observer] epsilon above "
                f"{0.5 / rate:.3g} s")
        return values

    @classmethod
    def initial(cls, table, context, values):
        # The high-gain observer starts at the measured angles with zero rate; the
        # disturbance observer from D̂(0) = 0 with that rate.
        return {"observer": observer_initial(table, context, values, rate=np.zeros(3)),
                "pi1": context.y0[0:3]}
