"""The nominal attitude model ``M_0``, ``C_0`` used by the NN controllers (Remark 3).

The paper asks for a "virtual part" ``M_0(x_r1)``, ``C_0(x_r1, x_r2)`` of the
attitude dynamics such that ``Ṁ_0 − 2 C_0`` is skew-symmetric (Property 1), and
leaves it otherwise open. ``M_r = I_p T`` itself is not symmetric, so it cannot
serve. fwmav takes the Lagrangian form of the same rigid body with a nominal
inertia ``I_0`` (by default the principal part of ``I_p``, products of inertia
unknown):

    M_0 = Tᵀ I_0 T,        C_0 = Tᵀ I_0 Ṫ − Tᵀ skew(I_0 T q̇_r) T,

for which ``Ṁ_0 − 2 C_0 = (ṪᵀI_0T − TᵀI_0Ṫ) + 2 Tᵀ skew(I_0 T q̇_r) T`` is
skew-symmetric and ``M_0`` symmetric positive definite away from θ2 = ±π/2.
See docs/paper-notes.md.
"""
import numpy as np
from numba import njit

from ..vehicle.kinematics import euler_rate_matrix_dot_t, euler_rate_matrix_t, euler_trig
from ..linalg3 import mm, msub, mtm, mv, rows, skew


@njit(cache=True, error_model="numpy", inline="always")
def nominal_inertia_matrix_t(inertia0, t):
    """``M_0 = Tᵀ I_0 T`` from ``T``; tuples in and out."""
    return mtm(t, mm(inertia0, t))


@njit(cache=True, error_model="numpy", inline="always")
def nominal_coriolis_matrix_t(inertia0, t, t_dot, dq):
    """``C_0 = Tᵀ I_0 Ṫ − Tᵀ skew(I_0 T q̇_r) T`` from ``T`` and ``Ṫ``; tuples in and out."""
    return mtm(t, msub(mm(inertia0, t_dot), mm(skew(mv(inertia0, mv(t, dq))), t)))


@njit(cache=True, error_model="numpy")
def nominal_inertia_matrix(inertia0, q):
    """``M_0(q_r) = T(q_r)ᵀ I_0 T(q_r)``."""
    return np.array(nominal_inertia_matrix_t(rows(inertia0), euler_rate_matrix_t(euler_trig(q))))


@njit(cache=True, error_model="numpy")
def nominal_coriolis_matrix(inertia0, q, dq):
    """``C_0(q_r, q̇_r) = Tᵀ I_0 Ṫ − Tᵀ skew(I_0 T q̇_r) T`` (Property 1 holds)."""
    trig = euler_trig(q)
    return np.array(nominal_coriolis_matrix_t(rows(inertia0), euler_rate_matrix_t(trig),
                                              euler_rate_matrix_dot_t(trig, dq), dq))
