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
from numba import njit

from ..vehicle.kinematics import euler_rate_matrix, euler_rate_matrix_dot, skew

from ..linalg3 import mm, mtm, mv


@njit(cache=True)
def nominal_inertia_matrix(inertia0, q):
    """``M_0(q_r) = T(q_r)ᵀ I_0 T(q_r)``."""
    t = euler_rate_matrix(q)
    return mtm(t, mm(inertia0, t))


@njit(cache=True)
def nominal_coriolis_matrix(inertia0, q, dq):
    """``C_0(q_r, q̇_r) = Tᵀ I_0 Ṫ − Tᵀ skew(I_0 T q̇_r) T`` (Property 1 holds)."""
    t = euler_rate_matrix(q)
    return mtm(t, mm(inertia0, euler_rate_matrix_dot(q, dq)) - mm(skew(mv(inertia0, mv(t, dq))), t))
