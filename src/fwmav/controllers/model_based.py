"""Model-based attitude control with the nonlinear disturbance observer, eqs. (10)–(18).

    u_r0 = −e_r1 − K_2 e_r2 − D̂_r + C_r(x_r1, x_r2) x_r2 + M_r(x_r1) α̇_r1      (18)

with the true ``M_r``, ``C_r`` of the vehicle (eq. 1) and the observer (12)–(13).

``−e_r1`` is the term that cancels the cross term ``e_r1ᵀ e_r2`` of ``V̇`` for
``V = ½ e_r1ᵀ e_r1 + ½ e_r2ᵀ M_r e_r2``. fwmav writes it ``−P e_r1`` with a symmetric
positive-definite weight ``P`` (``V = ½ e_r1ᵀ P e_r1 + …``; the paper: ``P = I``),
because on an insect-scale vehicle the unit weight alone sets a stiffness of
1 N·m/rad, i.e. ``ω ≈ (1/I_p)^½ ≈ 500 rad/s`` (docs/paper-notes.md).
"""
import numpy as np
from numba import njit

from ..observers.disturbance import disturbance_estimate_t, disturbance_observer_rate_t
from ..vehicle.attitude import coriolis_matrix_t
from ..vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t, euler_trig
from .backstepping import backstepping_law, tracking_errors_t
from ..linalg3 import inv3, mm, mv, rows, sub


@njit(cache=True, error_model="numpy", inline="always")
def model_based_attitude_t(x1, x2, x1d, dx1d, ddx1d, z, trig, inertia, k1, k2, k_obs,
                           e1_weight):
    """:func:`model_based_attitude` on tuples: ``(u, dz, d_hat)``.

    ``trig`` holds the sines and cosines of ``x1``
    (:func:`~fwmav.vehicle.kinematics.euler_trig`); the matrices are tuples.
    """
    e1, e2, alpha, dalpha = tracking_errors_t(x1, x2, x1d, dx1d, ddx1d, k1)
    t = euler_rate_matrix_t(trig)
    m = mm(inertia, t)                                                      # M_r = I_p T
    cx2 = mv(coriolis_matrix_t(inertia, t, euler_rate_matrix_dot_t(trig, x2), x2), x2)
    d_hat = disturbance_estimate_t(z, k_obs, e2)                            # (13)
    u = backstepping_law(mv(e1_weight, e1), mv(k2, e2), d_hat, cx2, mv(m, dalpha))   # (18)
    dz = disturbance_observer_rate_t(k_obs, inv3(m), sub(u, cx2), d_hat, dalpha)    # (12)
    return u, dz, d_hat


@njit(cache=True, error_model="numpy")
def model_based_attitude(x1, x2, x1d, dx1d, ddx1d, z, inertia, k1, k2, k_obs, e1_weight):
    """Torque (18) and observer rate (12).

    Parameters
    ----------
    x1, x2 : ndarray (3,)
        Euler angles (rad) and their rates (rad/s).
    x1d, dx1d, ddx1d : ndarray (3,)
        Reference (78) and its derivatives.
    z : ndarray (3,)
        Observer state ``ê_r3``.
    inertia : ndarray (3, 3)
        ``I_p`` used by the model (the true one in the paper).
    k1, k2, k_obs : ndarray (3, 3)
        Gains ``K_1``, ``K_2`` and the observer gain ``K``.
    e1_weight : ndarray (3, 3)
        Weight ``P`` of ``−P e_r1`` (the paper: ``I``).

    Returns
    -------
    u : ndarray (3,)
        Body torque, N·m.
    dz : ndarray (3,)
        ``dê_r3/dt``.
    d_hat : ndarray (3,)
        Disturbance estimate ``D̂_r`` (13).
    """
    u, dz, d_hat = model_based_attitude_t(x1, x2, x1d, dx1d, ddx1d, z, euler_trig(x1),
                                          rows(inertia), rows(k1), rows(k2), rows(k_obs),
                                          rows(e1_weight))
    return np.array(u), np.array(dz), np.array(d_hat)


# ---- the component: (18) with (12) as a scenario names it ("model-based") -------------

from ..components import AttitudeController, Param, State, compiled  # noqa: E402
from ..linalg3 import load3, store3  # noqa: E402
from ..observers.disturbance import observer_start  # noqa: E402
from ..schema import scenario as _schema  # noqa: E402

#: The gains of the backstepping controllers, as their tables name them.
BACKSTEPPING_GAINS = {
    "K1": Param((3, 3), "K_1 of the backstepping errors", "1/s"),
    "K2": Param((3, 3), "K_2 of the control law", "N m s/rad"),
    "observer_gain": Param((3, 3), "gain K of the disturbance observer", "N m s/rad"),
    "e1_weight": Param((3, 3), "weight P of -P e_1", "N m/rad"),
}


def observer_initial(table, context, values, rate=None):
    """``ê_r3(0) = −K e_r2(0)``: the attitude observer starts from ``D̂_r(0) = 0``."""
    y0 = context.y0
    return observer_start(values["observer_gain"], values["K1"], y0[0:3],
                          y0[3:6] if rate is None else rate, *context.reference0)


@compiled
def model_based_update(t, y, trig, ref, observer, observer_rate, inertia, K1, K2,
                       observer_gain, e1_weight):
    """(18) with the observer (12)-(13) on the measured angles and rates."""
    qd, dqd, ddqd = ref
    torque, dz, d_hat = model_based_attitude_t(
        load3(y, 0), load3(y, 3), qd, dqd, ddqd, load3(observer), trig, rows(inertia),
        rows(K1), rows(K2), rows(observer_gain), rows(e1_weight))
    store3(observer_rate, dz)
    return torque, d_hat


class ModelBased(AttitudeController):
    """Model-based attitude control (18) with the disturbance observer (12)-(13)."""
    name = "model-based"
    equation = "(18)"
    Table = _schema.ModelBased
    states = {"observer": State(3, "disturbance observer state ê_r3 of (12)")}
    parameters = {"inertia": Param((3, 3), "the controller's model of I_p", "kg m^2"),
                  **BACKSTEPPING_GAINS}
    update = model_based_update

    @classmethod
    def values(cls, table, context):
        from ..scenarios.controller_model import controller_inertia
        values = {n: table_matrix(table, n) for n in BACKSTEPPING_GAINS}
        values["inertia"] = controller_inertia(context.scenario, context.vehicle)
        return values

    @classmethod
    def initial(cls, table, context, values):
        return {"observer": observer_initial(table, context, values)}


def table_matrix(table, name):
    """A 3×3 gain of a table, in the file formats' shorthands."""
    from ..schema.base import matrix
    return matrix(getattr(table, name))
