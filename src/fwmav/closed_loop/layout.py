"""The flat parameter vector ``p`` and the closed-loop state vector ``x``.

Compiled code receives every constant of a run in one float64 vector ``p`` (so
that the integrator and the right-hand sides can be cached by numba) and
integrates one state vector ``x``. This module is the single place where both
layouts are defined.

State vector (the states the paper integrates are all here, none hidden):

====================  ======  ==========================================================
slice                 size    meaning
====================  ======  ==========================================================
``Q``                 3       Euler angles ``x_r1 = q_r`` (rad)
``DQ``                3       Euler-angle rates ``x_r2`` (rad/s)
``QT``                3       position ``x_t1 = q_t`` (m)
``DQT``               3       velocity ``x_t2`` (m/s)
``OBS_T``             3       position disturbance observer ``ê_t3`` (69)
``OBS_R``             3       attitude disturbance observer ``ê_r3`` (12)/(29)/(50);
                              absent for PD
``HGO``               6       high-gain observer ``(π_1, x̂_r2)`` (42)–(43); output feedback only
``W``                 3·N     RBF weights ``Ŵ`` (N, 3) row-major, (26)/(47); NN only
actuator              6       applied torques and forces ``u_a`` of a first-order actuator
                              lag, last in ``x``; only when the scenario has a lag
====================  ======  ==========================================================

Everything from ``OBS_T`` up to the actuator states is a state of the controller;
in sampled-data runs those are advanced by the controller itself, sample by sample
(:mod:`fwmav.closed_loop.sampled`).
"""
import numpy as np
from numba import njit

# attitude controller kinds
PD, MODEL_BASED, NN_FULL_STATE, NN_OUTPUT_FEEDBACK = 0, 1, 2, 3
KIND_NAMES = ("pd", "model-based", "nn-full-state", "nn-output-feedback")

# state offsets
Q, DQ, QT, DQT, OBS_T, OBS_R = 0, 3, 6, 9, 12, 15
PLANT_SIZE = 12
HGO_FULL_STATE_W = 18   # where W starts for the full-state NN controller
HGO = 18                # output feedback: (π_1, x̂_r2) at 18:24, W from 24

# parameter offsets (3x3 matrices are stored row-major in 9 slots)
P_INERTIA = 0          # true I_p
P_INERTIA0 = 9         # nominal I_0 of M_0, C_0 (NN controllers)
P_MASS = 18            # true m
P_GRAVITY = 19
P_MASS0 = 20           # position controller's model of m
P_K1 = 21              # attitude K_1 (PD: K_p)
P_K2 = 30              # attitude K_2 (PD: K_d)
P_KOBS_R = 39          # attitude observer gain K
P_K3 = 48              # position K_3
P_K4 = 57              # position K_4
P_KOBS_T = 66          # position observer gain K_d
P_GAMMA = 75           # 3 adaptation gains γ_i (Γ_i = γ_i I)
P_SIGMA = 78           # 3 σ_i
P_EPSILON = 81         # high-gain observer ε (s)
P_LAMBDA = 82          # high-gain observer λ̄_1
P_PITCH_LIMIT = 83     # |pitch| (rad) beyond which the run is stopped (T singular at π/2)
P_STATE_LIMIT = 84     # max |x_i| of the plant state before the run is called diverged
P_REFERENCE = 85       # (4, 6): amplitude, frequency, phase, offset of (78)-(79)
P_DISTURBANCE = 109    # (4, 6) of (80)
P_NODES = 133          # N, number of RBF nodes
P_WIDTH = 134          # RBF width b
P_INERTIA_C = 135      # the controller's model of I_p (model-based (18); source of I_0)
P_LIMIT = 144          # 6 actuator saturation limits (N m, N); inf = none
P_DEAD_ZONE = 150      # 6 actuator dead-zone half-widths; 0 = none
P_LAG = 156            # 6 actuator lag time constants (s); 0 = none
P_ACTUATOR = 162       # index of the actuator states in x, or -1 without a lag
P_STEP_TIME = 163      # 6 disturbance step times (s); inf = no step
P_STEP_SIZE = 169      # 6 disturbance step sizes (N m, N)
P_GUSTS = 175          # number G of gust components per axis (table after the centres)
P_HOLD = 176           # 6 commanded inputs held by a sampled-data controller
P_WEIGHT_R = 182       # weight P of −P e_r1 in (18), (24), (46) (the paper: I)
P_WEIGHT_T = 191       # weight P_t of −P_t e_t1 in (73) (the paper: I)
P_TAYLOR_ORDER = 200   # order of the Taylor polynomial of the smooth disturbance, -1: exact
P_TAYLOR_T0 = 201      # its expansion time (s), a sample instant of a sampled-data run
P_TAYLOR = 202         # its coefficients (TAYLOR_MAX_ORDER + 1, 6), row m = D^(m)(t0) / m!
TAYLOR_MAX_ORDER = 11
P_TAYLOR_EVERY = 274   # samples between two expansions of the polynomial
P_CENTRES = 275        # (N, 12) RBF centres, then the gust table (G, 3, 6)
P_FIXED_SIZE = 275


@njit(cache=True)
def weights_offset(kind):
    """Index of the first RBF weight in the state vector of ``kind``."""
    return HGO + 6 if kind == NN_OUTPUT_FEEDBACK else HGO_FULL_STATE_W


def controller_state_end(kind, nodes):
    """End of the controller states (``OBS_T`` up to here) in ``x``: the plant and controllers."""
    if kind == PD:
        return OBS_R
    if kind == MODEL_BASED:
        return OBS_R + 3
    return weights_offset(kind) + 3 * nodes


def state_size(kind, nodes, lag=False):
    """Length of the closed-loop state vector; ``lag`` adds the 6 actuator states."""
    return controller_state_end(kind, nodes) + (6 if lag else 0)


@njit(cache=True)
def gust_offset(p):
    """Index of the gust table ``(G, 3, 6)`` (amplitude, ω, phase per axis) in ``p``."""
    return P_CENTRES + 12 * int(p[P_NODES])


def parameter_vector(*, inertia, inertia0, mass, gravity, mass0, k1, k2, k_obs_r, k3, k4,
                     k_obs_t, gamma, sigma, epsilon, lam, pitch_limit, state_limit,
                     reference, disturbance, centres, width, inertia_c=None,
                     limit=np.inf, dead_zone=0.0, lag=0.0, actuator_offset=-1,
                     step_time=np.inf, step_size=0.0, gusts=None, weight_r=None,
                     weight_t=None):
    """Pack the constants of one run into the flat vector ``p`` (see the offsets above).

    The realism entries default to "off": no saturation, dead zone, lag, step or gust,
    a controller model equal to the vehicle (``inertia_c = inertia``), and the paper's
    unit weights of ``−e_1`` (``weight_r = weight_t = I``).
    """
    centres = np.asarray(centres, dtype=float).reshape(-1, 12)
    gusts = np.zeros((0, 3, 6)) if gusts is None else np.asarray(gusts, dtype=float)
    p = np.zeros(P_FIXED_SIZE + centres.size + gusts.size)

    def put(offset, value):
        value = np.asarray(value, dtype=float).ravel()
        p[offset:offset + value.size] = value

    put(P_INERTIA, inertia)
    put(P_INERTIA0, inertia0)
    put(P_MASS, mass)
    put(P_GRAVITY, gravity)
    put(P_MASS0, mass0)
    put(P_K1, k1)
    put(P_K2, k2)
    put(P_KOBS_R, k_obs_r)
    put(P_K3, k3)
    put(P_K4, k4)
    put(P_KOBS_T, k_obs_t)
    put(P_GAMMA, np.broadcast_to(gamma, (3,)))
    put(P_SIGMA, np.broadcast_to(sigma, (3,)))
    put(P_EPSILON, epsilon)
    put(P_LAMBDA, lam)
    put(P_PITCH_LIMIT, pitch_limit)
    put(P_STATE_LIMIT, state_limit)
    put(P_REFERENCE, np.asarray(reference, dtype=float).reshape(4, 6))
    put(P_DISTURBANCE, np.asarray(disturbance, dtype=float).reshape(4, 6))
    put(P_NODES, centres.shape[0])
    put(P_WIDTH, width)
    put(P_INERTIA_C, inertia if inertia_c is None else inertia_c)
    put(P_LIMIT, np.broadcast_to(limit, (6,)))
    put(P_DEAD_ZONE, np.broadcast_to(dead_zone, (6,)))
    put(P_LAG, np.broadcast_to(lag, (6,)))
    put(P_ACTUATOR, actuator_offset)
    put(P_STEP_TIME, np.broadcast_to(step_time, (6,)))
    put(P_STEP_SIZE, np.broadcast_to(step_size, (6,)))
    put(P_GUSTS, gusts.shape[0])
    put(P_WEIGHT_R, np.eye(3) if weight_r is None else weight_r)
    put(P_WEIGHT_T, np.eye(3) if weight_t is None else weight_t)
    put(P_TAYLOR_ORDER, -1)
    put(P_TAYLOR_EVERY, 1)
    put(P_CENTRES, centres)
    put(P_CENTRES + centres.size, gusts)
    return p
