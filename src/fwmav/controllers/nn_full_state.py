"""Full-state-feedback RBF neural-network attitude control, eqs. (24)–(30).

    u_r1 = −e_r1 − K_2 e_r2 − D̂_r + C_0(x_r1, x_r2) α_r1 + Ŵᵀ S(Z)        (24)
    dŴ_i/dt = −Γ_i [S_i(Z) e_r2i + σ_i Ŵ_i]                               (26)
    dê_r3/dt = −K M_0⁻¹ (u_r1 − C_0 x_r2 + D̂_r)                            (29)

with the network input ``Z = [x_r1, x_r2, ė_r2, α̇_r1]`` (after eq. 25) and the
nominal model ``M_0``, ``C_0`` of :mod:`fwmav.controllers.nominal`.

``ė_r2`` depends on the torque, which depends on ``S(Z)``: an algebraic loop. It
is broken by taking ``ė_r2`` from the nominal error dynamics (27) without the
network term and with the lumped disturbance taken as cancelled by the observer,
``M_0 ė_r2 ≈ −P e_r1 − (K_2 + C_0) e_r2`` (docs/paper-notes.md). ``P`` weighs the
``−e_r1`` term as in :mod:`fwmav.controllers.model_based` (the paper: ``P = I``).

The law is written once, :func:`nn_attitude_law`, for a rate signal that is the
measured ``x_r2`` here and the high-gain estimate ``x̂_r2`` in the output-feedback
controller (46)–(50).
"""
import numpy as np
from numba import njit

from ..observers.disturbance import disturbance_estimate_t, disturbance_observer_rate_t
from ..vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t, euler_trig
from .backstepping import backstepping_law, tracking_errors_t
from .nominal import nominal_coriolis_matrix_t, nominal_inertia_matrix_t
from .rbf_network import adaptive_law_into, network_output_t, rbf_basis_into
from ..linalg3 import add, inv3, load3, madd, mv, neg, rows, sub


@njit(cache=True, error_model="numpy", inline="always")
def nn_attitude_law_t(x1, rate, x1d, dx1d, ddx1d, z, w, trig, inertia0, k1, k2, k_obs,
                      centres, width, gamma, sigma, e1_weight, dw, s):
    """:func:`nn_attitude_law` on tuples: returns ``(u, dz, d_hat)``, writes ``dŴ/dt`` into ``dw``.

    ``trig`` holds the sines and cosines of ``x1``
    (:func:`~fwmav.vehicle.kinematics.euler_trig`); the matrices are tuples; ``w``,
    ``dw`` (nodes, 3) and ``centres`` (nodes, 12) arrays; ``s`` (nodes,) receives ``S(Z)``.
    """
    e1, e2, alpha, dalpha = tracking_errors_t(x1, rate, x1d, dx1d, ddx1d, k1)
    t = euler_rate_matrix_t(trig)
    m0_inv = inv3(nominal_inertia_matrix_t(inertia0, t))
    c0 = nominal_coriolis_matrix_t(inertia0, t, euler_rate_matrix_dot_t(trig, rate), rate)
    d_hat = disturbance_estimate_t(z, k_obs, e2)                            # (13)
    pe1 = mv(e1_weight, e1)
    de2 = neg(mv(m0_inv, add(pe1, mv(madd(k2, c0), e2))))                  # ė_r2 from (27)
    rbf_basis_into(load3(x1) + load3(rate) + de2 + dalpha, centres, width, s)   # Z after (25)
    u = backstepping_law(pe1, mv(k2, e2), d_hat, mv(c0, alpha), network_output_t(w, s))  # (24)
    adaptive_law_into(s, e2, w, gamma, sigma, dw)                           # (26), (47)
    dz = disturbance_observer_rate_t(k_obs, m0_inv, sub(u, mv(c0, rate)), d_hat,
                                     (0.0, 0.0, 0.0))                       # (29), (50)
    return u, dz, d_hat


@njit(cache=True, error_model="numpy")
def nn_attitude_law(x1, rate, x1d, dx1d, ddx1d, z, w, inertia0, k1, k2, k_obs,
                    centres, width, gamma, sigma, e1_weight):
    """Torque (24)/(46), adaptive law (26)/(47) and observer (29)/(50) for a given rate signal.

    Parameters
    ----------
    x1 : ndarray (3,)
        Measured Euler angles, rad.
    rate : ndarray (3,)
        Euler-angle rates used by the law: ``x_r2`` (24) or ``x̂_r2`` (46), rad/s.
    x1d, dx1d, ddx1d : ndarray (3,)
        Reference (78) and its derivatives.
    z : ndarray (3,)
        Observer state ``ê_r3``.
    w : ndarray (nodes, 3)
        Network weights ``Ŵ``.
    inertia0 : ndarray (3, 3)
        Nominal inertia ``I_0`` of ``M_0``, ``C_0``.
    k1, k2, k_obs : ndarray (3, 3)
        ``K_1``, ``K_2``, observer gain ``K``.
    centres : ndarray (nodes, 12)
        RBF centres; width : float, RBF width ``b``.
    gamma, sigma : ndarray (3,)
        Adaptation gains ``Γ_i = γ_i I`` and σ-modification constants.
    e1_weight : ndarray (3, 3)
        Weight ``P`` of ``−P e_r1`` (the paper: ``I``).

    Returns
    -------
    u, dz, dw, d_hat
        Torque (N·m), ``dê_r3/dt``, ``dŴ/dt``, ``D̂_r``.
    """
    dw = np.empty_like(w)
    u, dz, d_hat = nn_attitude_law_t(x1, rate, x1d, dx1d, ddx1d, z, w, euler_trig(x1),
                                     rows(inertia0), rows(k1), rows(k2), rows(k_obs), centres,
                                     width, gamma, sigma, rows(e1_weight), dw,
                                     np.empty(centres.shape[0]))
    return np.array(u), np.array(dz), dw, np.array(d_hat)


@njit(cache=True, error_model="numpy")
def nn_full_state_attitude(x1, x2, x1d, dx1d, ddx1d, z, w, inertia0, k1, k2, k_obs,
                           centres, width, gamma, sigma, e1_weight):
    """Full-state-feedback NN controller (24), (26), (29): the law fed with the measured rates."""
    return nn_attitude_law(x1, x2, x1d, dx1d, ddx1d, z, w, inertia0, k1, k2, k_obs,
                           centres, width, gamma, sigma, e1_weight)


# ---- the component: (24), (26), (29) as a scenario names it ("nn-full-state") ----------

from ..components import AttitudeController, Param, State, compiled  # noqa: E402
from ..linalg3 import store3  # noqa: E402
from ..schema import scenario as _schema  # noqa: E402
from .model_based import BACKSTEPPING_GAINS, observer_initial, table_matrix  # noqa: E402
from .rbf_network import rbf_centres  # noqa: E402

#: What both NN controllers declare: the nominal model, the gains and the network.
NN_PARAMETERS = {
    "inertia0": Param((3, 3), "inertia I_0 of the nominal model M_0 = T' I_0 T", "kg m^2"),
    **BACKSTEPPING_GAINS,
    "centres": Param(("nodes", 12), "RBF centres"),
    "width": Param((), "width b of the Gaussian basis functions"),
    "gamma": Param(3, "learning rates gamma_i (Gamma_i = gamma_i I) of (26)"),
    "sigma": Param(3, "sigma-modification of (26)"),
}
#: The weights Ŵ are small (about 1e-7) and enter only through the torque ŴᵀS: held to
#: an absolute tolerance of rtol (fwmav.simulation.absolute_tolerance, "Engine" in
#: docs/paper-notes.md).
WEIGHTS = State(("nodes", 3), "RBF weights Ŵ (nodes, 3) of (26)/(47)", atol=1.0)


def nn_dims(table, context):
    return {"nodes": table.network.nodes}


def nn_values(table, context):
    """The NN controllers' parameters from their table and the controllers' model."""
    from ..scenarios.controller_model import nominal_inertia
    from ..schema.base import vector
    net = table.network
    values = {n: table_matrix(table, n) for n in BACKSTEPPING_GAINS}
    values.update(inertia0=nominal_inertia(context.scenario, context.vehicle),
                  centres=rbf_centres(net.nodes, net.centre_range), width=float(net.width),
                  gamma=vector(net.gamma), sigma=vector(net.sigma))
    return values


@compiled
def nn_full_state_update(t, y, trig, ref, observer, observer_rate, weights, weights_rate,
                         inertia0, K1, K2, observer_gain, e1_weight, centres, width, gamma,
                         sigma, basis):
    """(24), (26), (29) on the measured angles and rates."""
    qd, dqd, ddqd = ref
    torque, dz, d_hat = nn_attitude_law_t(
        load3(y, 0), load3(y, 3), qd, dqd, ddqd, load3(observer), weights, trig,
        rows(inertia0), rows(K1), rows(K2), rows(observer_gain), centres, width,
        load3(gamma), load3(sigma), rows(e1_weight), weights_rate, basis)
    store3(observer_rate, dz)
    return torque, d_hat


class NNFullState(AttitudeController):
    """Full-state RBF neural-network attitude control (24), (26) with the observer (29)."""
    name = "nn-full-state"
    equation = "(24)"
    Table = _schema.NNFullState
    states = {"observer": State(3, "disturbance observer state ê_r3 of (29)"),
              "weights": WEIGHTS}
    parameters = NN_PARAMETERS
    scratch = {"basis": Param(("nodes",), "the RBF basis S(Z)")}
    update = nn_full_state_update
    dims = staticmethod(nn_dims)
    values = staticmethod(nn_values)

    @classmethod
    def initial(cls, table, context, values):
        return {"observer": observer_initial(table, context, values)}
