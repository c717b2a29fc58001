"""Model-based position control with its disturbance observer, eqs. (64)–(73).

    u_t = R_IB(q_r)⁻¹ [−e_t1 − K_4 e_t2 − D̂_t + G_t + M_t α̇_t1]         (73)
    D̂_t = ê_t3 + K_d e_t2                                            (67)
    dê_t3/dt = −K_d M_t⁻¹ [R_IB(q_r) u_t + D̂_t − G_t − M_t α̇_t1]      (69)

with ``α_t1 = ẋ_t1d − K_3 e_t1`` (65). The paper's position gains are named
Kt3 = ``K_3``, Kt4 = ``K_4`` and K5 = ``K_d``. ``mass`` is the controller's
model of ``m`` (the true mass in the paper). As in the attitude loop, ``−e_t1`` is
weighted, ``−P_t e_t1`` (the paper: ``P_t = I``; see :mod:`.model_based`).
"""
import numpy as np
from numba import njit

from ..observers.disturbance import disturbance_estimate_t, disturbance_observer_rate_t
from ..vehicle.kinematics import euler_trig, rotation_inertial_from_body_t
from ..vehicle.position import gravity_vector_t
from .backstepping import backstepping_law, tracking_errors_t
from ..linalg3 import mtv, mv, rows, scale, sub


@njit(cache=True, error_model="numpy", inline="always")
def position_force_t(x1, x2, x1d, dx1d, ddx1d, z, mass, gravity, k3, k4, k_obs, e1_weight):
    """The inertial force (73) asks for, before ``R_IB⁻¹``: ``(F, d_hat, α̇_t1, G_t)``."""
    e1, e2, alpha, dalpha = tracking_errors_t(x1, x2, x1d, dx1d, ddx1d, k3)
    d_hat = disturbance_estimate_t(z, k_obs, e2)                            # (67)
    g_t = gravity_vector_t(mass, gravity)
    wanted = backstepping_law(mv(e1_weight, e1), mv(k4, e2), d_hat, g_t, scale(mass, dalpha))
    return wanted, d_hat, dalpha, g_t


@njit(cache=True, error_model="numpy", inline="always")
def position_observer_rate_t(k_obs, mass, applied, g_t, d_hat, dalpha):
    """``dê_t3/dt`` of (69) for the inertial force ``applied`` = ``R_IB u_t``."""
    one, zero = 1.0 / mass, 0.0 / mass
    m_inv = (one, zero, zero), (zero, one, zero), (zero, zero, one)         # M_t⁻¹
    return disturbance_observer_rate_t(k_obs, m_inv, sub(applied, g_t), d_hat, dalpha)


@njit(cache=True, error_model="numpy", inline="always")
def position_control_t(x1, x2, x1d, dx1d, ddx1d, z, trig, mass, gravity, k3, k4, k_obs,
                       e1_weight):
    """:func:`position_control` on tuples: ``(u, dz, d_hat)``.

    ``trig`` holds the sines and cosines of the Euler angles
    (:func:`~fwmav.vehicle.kinematics.euler_trig`); the gains are matrix tuples.
    """
    wanted, d_hat, dalpha, g_t = position_force_t(x1, x2, x1d, dx1d, ddx1d, z, mass, gravity,
                                                  k3, k4, k_obs, e1_weight)
    r = rotation_inertial_from_body_t(trig)
    u = mtv(r, wanted)                                                      # (73), R_IB⁻¹ = R_IBᵀ
    dz = position_observer_rate_t(k_obs, mass, mv(r, u), g_t, d_hat, dalpha)   # (69)
    return u, dz, d_hat


@njit(cache=True, error_model="numpy")
def position_control(x1, x2, x1d, dx1d, ddx1d, z, q_r, mass, gravity, k3, k4, k_obs, e1_weight):
    """Body-frame force (73) and observer rate (69).

    Parameters
    ----------
    x1, x2 : ndarray (3,)
        Position (m) and velocity (m/s) in the inertial frame.
    x1d, dx1d, ddx1d : ndarray (3,)
        Reference (79) and its derivatives.
    z : ndarray (3,)
        Observer state ``ê_t3``.
    q_r : ndarray (3,)
        Euler angles, for ``R_IB(q_r)``.
    mass, gravity : float
        Model of ``m`` (kg) and ``g`` (m/s²).
    k3, k4, k_obs : ndarray (3, 3)
        ``K_3``, ``K_4``, ``K_d``.
    e1_weight : ndarray (3, 3)
        ``P_t`` (the paper: ``I``).

    Returns
    -------
    u, dz, d_hat
        Force in body axes (N), ``dê_t3/dt``, ``D̂_t``.
    """
    u, dz, d_hat = position_control_t(x1, x2, x1d, dx1d, ddx1d, z, euler_trig(q_r), mass,
                                      gravity, rows(k3), rows(k4), rows(k_obs), rows(e1_weight))
    return np.array(u), np.array(dz), np.array(d_hat)


# ---- the component: (73) with (67)-(69) as a scenario names it ("model-based") --------

from ..components import Param, PositionController, State, compiled  # noqa: E402
from ..linalg3 import load3, store3  # noqa: E402
from ..observers.disturbance import observer_start  # noqa: E402
from ..schema import scenario as _schema  # noqa: E402


@compiled
def model_based_position_update(t, y, trig, ref, observer, observer_rate, mass, gravity, K3,
                                K4, observer_gain, e1_weight):
    """(73) with the observer (67)-(69) on the measured position, velocity and angles."""
    xd, dxd, ddxd = ref
    force, dz, d_hat = position_control_t(
        load3(y, 6), load3(y, 9), xd, dxd, ddxd, load3(observer), trig, mass, gravity,
        rows(K3), rows(K4), rows(observer_gain), rows(e1_weight))
    store3(observer_rate, dz)
    return force, d_hat


class ModelBasedPosition(PositionController):
    """Model-based position control (73) with the disturbance observer (67)-(69)."""
    name = "model-based"
    equation = "(73)"
    Table = _schema.Position
    states = {"observer": State(3, "disturbance observer state ê_t3 of (69)")}
    parameters = {
        "mass": Param((), "the controller's model of m", "kg"),
        "gravity": Param((), "g", "m/s^2"),
        "K3": Param((3, 3), "K_3 of (65)", "1/s"),
        "K4": Param((3, 3), "K_4 of (73)", "N s/m"),
        "observer_gain": Param((3, 3), "gain K_d of the observer (67)-(69)", "N s/m"),
        "e1_weight": Param((3, 3), "weight P_t of -P_t e_t1 in (73)", "N/m"),
    }
    update = model_based_position_update

    @classmethod
    def values(cls, table, context):
        from ..schema.base import matrix
        values = {n: matrix(getattr(table, n)) for n in ("K3", "K4", "observer_gain",
                                                         "e1_weight")}
        values.update(mass=context.scenario.model_error.mass_scale * context.vehicle.mass,
                      gravity=context.vehicle.gravity)
        return values

    @classmethod
    def initial(cls, table, context, values):
        # The observer starts from D̂_t(0) = 0: ê_t3(0) = −K_d e_t2(0) (67).
        y0, ref = context.y0, context.reference0
        return {"observer": observer_start(values["observer_gain"], values["K3"], y0[6:9],
                                           y0[9:12], *ref)}
