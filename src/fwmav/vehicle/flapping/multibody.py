"""The flapping vehicle as one multibody system: torso and the wings' four parts
(docs/flapping-model.md, "The vehicle as a multibody system").

The tree: the torso (the body whose state the loop integrates, at its point O, the
vehicle's centre of mass with the wings at rest), and per wing (side s, −1 left, +1 right)
the spar on the stroke joint φ, axis e_φ-joint = −s e_z through the hinge h, and the
membrane on the rotation joint ψ, axis e_ψ-joint = s e_span through the same hinge
(:mod:`.frames`). The generalised accelerations are

    z = (ω̇, a, φ̈_L, ψ̈_L, φ̈_R, ψ̈_R)

with ω̇ the torso's angular acceleration and a the inertial acceleration of O (both in body
axes). A part k, centre ρ_k from O (r_k = ρ_k − h from its hinge), inertia I_k about its
centre, turns relative to the torso at Ω_k = Σ_j e_j q̇_j; its angular velocity is
w_k = ω + Ω_k and its accelerations are linear in z,

    α_k = ω̇ + Σ_j e_j q̈_j + β_k,                β_k = ω × Ω_k + Σ_j ė_j q̇_j
    a_k = a − ρ_k × ω̇ + Σ_j (e_j × r_k) q̈_j + γ_k,
    γ_k = ω × (ω × ρ_k) + 2 ω × ρ̇_k + (Σ_j ė_j q̇_j) × r_k + Ω_k × ρ̇_k,  ρ̇_k = Ω_k × r_k  (M1)

(ė_ψ = s φ̇ e_φ: the rotation axis turns with the stroke). With the partial velocities of
(M1) as the rows of J_k, the equations of motion (Kane's, or Newton–Euler of each part with
the joints' reactions eliminated) are

    M(q) z = Q − h,   M = Σ_k J_kᵀ diag(I_k, m_k) J_k,
    h = Σ_k J_kᵀ (I_k β_k + w_k × I_k w_k,  m_k γ_k)                                   (M2)

Q holds the external forces: on the torso's rows the torque about O and the force, body
axes (the air on the wings, the disturbance); on a joint's row its torque (motor, spring,
stops) and the air's torque about the hinge projected on the joint's axis. Uniform gravity
g_B (body axes) is taken out exactly: solving (M2) without it gives a − g_B in place of a.
Prescribed joints (the kinematics of :mod:`.kinematics`) move the torso through the first six
rows, M_bb z_b = Q_b − h_b − M_bj q̈ (M3); the motor-driven ones solve all ten (M2).

Nothing is dropped: with no external force the system's linear momentum and its angular
momentum about its centre of mass are constant (tests/vehicle/flapping), and the body's
motion agrees with MuJoCo's on the same tree. :func:`fixed_reaction` is the wrench of the
wings' motion on a torso held still (ω = 0, a = 0), which a force sensor of a tethered
vehicle reads.
"""
import math

import numpy as np
from numba import njit

from ...linalg3 import add, cross, dot, mm, mv, scale, sub, transpose
from .frames import wing_axes
from .layout import (G_COM_Y, G_HINGE, G_MEMBRANE_CENTRE, G_MEMBRANE_INERTIA, G_MEMBRANE_MASS,
                     G_SPAR_CENTRE, G_SPAR_INERTIA, G_SPAR_MASS, G_TORSO_CENTRE,
                     G_TORSO_INERTIA, G_TORSO_MASS)

#: Rows of the system (M2): ω̇ (3), a (3), then φ̈, ψ̈ of the left and the right wing.
SIZE = 10
_J = njit(cache=True, error_model="numpy", inline="always")


@_J
def hinge_of(side, g):
    """The hinge of the wing on ``side`` from O."""
    return g[G_HINGE], side * g[G_HINGE + 1] + (side - 1.0) * g[G_COM_Y], g[G_HINGE + 2]


@_J
def _tensor(g, at):
    return ((g[at], g[at + 1], g[at + 2]), (g[at + 3], g[at + 4], g[at + 5]),
            (g[at + 6], g[at + 7], g[at + 8]))


@_J
def _rotated(a0, a1, a2, local):
    """A L Aᵀ: the tensor ``local`` given in the axes a0, a1, a2 (the columns of A), in body
    axes."""
    a = ((a0[0], a1[0], a2[0]), (a0[1], a1[1], a2[1]), (a0[2], a1[2], a2[2]))
    return mm(mm(a, local), transpose(a))


@_J
def _along(a0, a1, a2, c0, c1, c2):
    return (a0[0] * c0 + a1[0] * c1 + a2[0] * c2, a0[1] * c0 + a1[1] * c1 + a2[1] * c2,
            a0[2] * c0 + a1[2] * c1 + a2[2] * c2)


@_J
def _part(mass, c, inertia, a0, a1, a2, hinge, omega, rate, rate_bias):
    """(M1) of one part: ``(r, ρ, I, P, f)`` with P = I β + w × I w and f = m γ."""
    r = _along(a0, a1, a2, c[0], c[1], c[2])
    rho = add(hinge, r)
    i_body = _rotated(a0, a1, a2, inertia)
    rho_dot = cross(rate, r)
    w = add(omega, rate)
    beta = add(cross(omega, rate), rate_bias)
    gamma = add(add(cross(omega, cross(omega, rho)), scale(2.0, cross(omega, rho_dot))),
                add(cross(rate_bias, r), cross(rate, rho_dot)))
    p = add(mv(i_body, beta), cross(w, mv(i_body, w)))
    return r, rho, i_body, p, scale(mass, gamma)


@_J
def _add_base(m_sys, h, mass, rho, i_body, p, f):
    """A body's share of the torso's rows of (M2)."""
    rr = dot(rho, rho)
    for i in range(3):
        for j in range(3):
            m_sys[i, j] += i_body[i][j] + mass * ((rr if i == j else 0.0) - rho[i] * rho[j])
        m_sys[3 + i, 3 + i] += mass
    # rotation-translation block m [ρ]×, and its transpose −m [ρ]×
    sk = ((0.0, -rho[2], rho[1]), (rho[2], 0.0, -rho[0]), (-rho[1], rho[0], 0.0))
    for i in range(3):
        for j in range(3):
            m_sys[i, 3 + j] += mass * sk[i][j]
            m_sys[3 + j, i] += mass * sk[i][j]
    top = add(p, cross(rho, f))
    for i in range(3):
        h[i] += top[i]
        h[3 + i] += f[i]


@_J
def _add_joint(m_sys, h, mass, rho, r, i_body, p, f, axis, row):
    """A part's share of the column and row of one joint above it: its coupling with the
    torso, and its bias."""
    er = cross(axis, r)
    c_rot = add(mv(i_body, axis), scale(mass, cross(rho, er)))
    for i in range(3):
        m_sys[i, row] += c_rot[i]
        m_sys[row, i] += c_rot[i]
        m_sys[3 + i, row] += mass * er[i]
        m_sys[row, 3 + i] += mass * er[i]
    h[row] += dot(axis, add(p, cross(r, f)))


@_J
def _add_pair(m_sys, mass, r, i_body, axis_i, row_i, axis_j, row_j):
    """A part's share of the entry of two joints above it (one entry; mirrored if apart)."""
    v = dot(axis_i, mv(i_body, axis_j)) + mass * dot(cross(axis_i, r), cross(axis_j, r))
    m_sys[row_i, row_j] += v
    if row_i != row_j:
        m_sys[row_j, row_i] += v


@njit(cache=True, error_model="numpy")
def assemble(omega, wings, g, m_sys, h):
    """M and h of (M2) into ``m_sys`` (≥ 10 × 10) and ``h`` (≥ 10) at the torso's rate
    ``omega`` and the wings' state ``wings`` (φ, φ̇, ψ, ψ̇ left then right). Returns the
    first moment S = Σ m_k ρ_k about O (the centre of mass is O + S / m)."""
    for i in range(SIZE):
        h[i] = 0.0
        for j in range(SIZE):
            m_sys[i, j] = 0.0
    m0 = g[G_TORSO_MASS]
    rho0 = (g[G_TORSO_CENTRE], g[G_TORSO_CENTRE + 1], g[G_TORSO_CENTRE + 2])
    i0 = _tensor(g, G_TORSO_INERTIA)
    _add_base(m_sys, h, m0, rho0, i0, cross(omega, mv(i0, omega)),
              scale(m0, cross(omega, cross(omega, rho0))))
    first = scale(m0, rho0)
    spar_i, membrane_i = _tensor(g, G_SPAR_INERTIA), _tensor(g, G_MEMBRANE_INERTIA)
    spar_c = (g[G_SPAR_CENTRE], g[G_SPAR_CENTRE + 1], g[G_SPAR_CENTRE + 2])
    membrane_c = (g[G_MEMBRANE_CENTRE], g[G_MEMBRANE_CENTRE + 1], g[G_MEMBRANE_CENTRE + 2])
    for w in range(2):
        side = 2.0 * w - 1.0
        phi, dphi, psi, dpsi = wings[4 * w], wings[4 * w + 1], wings[4 * w + 2], wings[4 * w + 3]
        span, tangent, chord, normal = wing_axes(side, phi, psi)
        hinge = hinge_of(side, g)
        e_phi = (0.0, 0.0, -side)
        e_psi = scale(side, span)
        row_phi, row_psi = 6 + 2 * w, 7 + 2 * w
        zero = (0.0, 0.0, 0.0)
        # the spar: stroke only, axes (span, vertical, tangent)
        m = g[G_SPAR_MASS]
        r, rho, ib, p, f = _part(m, spar_c, spar_i, span, (0.0, 0.0, 1.0), tangent, hinge,
                                 omega, scale(dphi, e_phi), zero)
        _add_base(m_sys, h, m, rho, ib, p, f)
        _add_joint(m_sys, h, m, rho, r, ib, p, f, e_phi, row_phi)
        _add_pair(m_sys, m, r, ib, e_phi, row_phi, e_phi, row_phi)
        first = add(first, scale(m, rho))
        # the membrane: stroke and rotation, axes (span, chord, normal)
        m = g[G_MEMBRANE_MASS]
        rate = add(scale(dphi, e_phi), scale(dpsi, e_psi))
        r, rho, ib, p, f = _part(m, membrane_c, membrane_i, span, chord, normal, hinge, omega,
                                 rate, scale(side * dphi * dpsi, tangent))
        _add_base(m_sys, h, m, rho, ib, p, f)
        _add_joint(m_sys, h, m, rho, r, ib, p, f, e_phi, row_phi)
        _add_joint(m_sys, h, m, rho, r, ib, p, f, e_psi, row_psi)
        _add_pair(m_sys, m, r, ib, e_phi, row_phi, e_phi, row_phi)
        _add_pair(m_sys, m, r, ib, e_phi, row_phi, e_psi, row_psi)
        _add_pair(m_sys, m, r, ib, e_psi, row_psi, e_psi, row_psi)
        first = add(first, scale(m, rho))
    return first


@njit(cache=True, error_model="numpy")
def solve(a, b, n):
    """Solve ``a[:n, :n] x = b[:n]`` for a symmetric positive definite ``a`` (Cholesky, in
    place: ``a`` is overwritten by its factor, ``b`` by ``x``)."""
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= a[j, k] * a[j, k]
        d = math.sqrt(d)
        a[j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / d
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= a[i, k] * b[k]
        b[i] = s / a[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= a[k, i] * b[k]
        b[i] = s / a[i, i]
    return b


@njit(cache=True, error_model="numpy")
def prescribed_motion(omega, wings, accel, load, g, m_sys, h):
    """(M3): the torso's ``(ω̇, a − g_B)`` when the joints follow ``wings`` (φ, φ̇, ψ, ψ̇
    per wing) with the accelerations ``accel`` (φ̈, ψ̈ per wing) under the external wrench
    ``load`` (6: torque about O, force; body axes, gravity excluded). ``m_sys`` (10 × 10)
    and ``h`` (10) are scratch; returns also the first moment S about O."""
    first = assemble(omega, wings, g, m_sys, h)
    for i in range(6):
        h[i] = load[i] - _row(m_sys, i, accel, 6, 4, h[i])
    solve(m_sys, h, 6)
    return (h[0], h[1], h[2]), (h[3], h[4], h[5]), first


@njit(cache=True, error_model="numpy")
def free_motion(omega, wings, load, armature, g, m_sys, h):
    """(M2) with every joint free and ``armature`` (kg m²) added to each stroke's diagonal
    (the motor's rotor seen through its gear, as MuJoCo's joint armature): ``z`` (10) into
    ``h`` under the generalised forces ``load`` (10: torque about O and force on the torso,
    body axes, gravity excluded; then the torques on φ, ψ of each wing). ``m_sys``
    (10 × 10) is scratch. Returns the first moment S about O."""
    first = assemble(omega, wings, g, m_sys, h)
    m_sys[6, 6] += armature
    m_sys[8, 8] += armature
    for i in range(SIZE):
        h[i] = load[i] - h[i]
    solve(m_sys, h, SIZE)
    return first


@_J
def _row(m_sys, i, values, start, count, base):
    """``base + Σ_j m_sys[i, start + j] values[j]`` over ``count`` entries."""
    s = base
    for j in range(count):
        s += m_sys[i, start + j] * values[j]
    return s


@njit(cache=True, error_model="numpy")
def fixed_reaction(wings, accel, g, m_sys, h):
    """The wrench (torque about O, force; body axes) that the wings' motion exerts on a
    torso held still, −(h_b + M_bj q̈) of (M2) at ω = 0: what a force sensor under a
    tethered vehicle reads besides the air. ``accel``: φ̈, ψ̈ per wing."""
    assemble((0.0, 0.0, 0.0), wings, g, m_sys, h)
    return ((-_row(m_sys, 0, accel, 6, 4, h[0]), -_row(m_sys, 1, accel, 6, 4, h[1]),
             -_row(m_sys, 2, accel, 6, 4, h[2])),
            (-_row(m_sys, 3, accel, 6, 4, h[3]), -_row(m_sys, 4, accel, 6, 4, h[4]),
             -_row(m_sys, 5, accel, 6, 4, h[5])))


@njit(cache=True, error_model="numpy")
def fixed_base_motion(wings, load, armature, g, m_sys, h):
    """The joints' rows of (M2) on a torso held still (ω = 0, a = 0): (φ̈, ψ̈) of each wing
    into ``h[0:4]`` under the joint torques ``load`` (4), with ``armature`` on each stroke."""
    assemble((0.0, 0.0, 0.0), wings, g, m_sys, h)
    for i in range(4):
        for j in range(4):
            m_sys[i, j] = m_sys[6 + i, 6 + j]
        h[i] = load[i] - h[6 + i]
    m_sys[0, 0] += armature
    m_sys[2, 2] += armature
    solve(m_sys, h, 4)
    return h


@njit(cache=True, error_model="numpy")
def momentum(omega, nu, wings, g, m_sys, h):
    """The system's momentum, body axes: ``(H_O, P, S)``, its angular momentum about O
    (moving with the torso), its linear momentum and its first moment about O, at the
    torso's rate ``omega`` and velocity ``nu`` (of O) and the wings' state ``wings``:
    the first six rows of ``M u`` with u = (ω, ν, q̇) (M of (M2))."""
    first = assemble(omega, wings, g, m_sys, h)
    u = (omega[0], omega[1], omega[2], nu[0], nu[1], nu[2], wings[1], wings[3], wings[5],
         wings[7])
    return ((_row(m_sys, 0, u, 0, SIZE, 0.0), _row(m_sys, 1, u, 0, SIZE, 0.0),
             _row(m_sys, 2, u, 0, SIZE, 0.0)),
            (_row(m_sys, 3, u, 0, SIZE, 0.0), _row(m_sys, 4, u, 0, SIZE, 0.0),
             _row(m_sys, 5, u, 0, SIZE, 0.0)), first)


def system_momentum(omega, nu, wings, g):
    """:func:`momentum` as arrays, with scratch of its own."""
    h_o, p, first = momentum(np.asarray(omega, float), np.asarray(nu, float),
                             np.asarray(wings, float), g, np.empty((SIZE, SIZE)),
                             np.empty(SIZE))
    return np.array(h_o), np.array(p), np.array(first)


@_J
def joint_torques(side, axes, force, torque, g):
    """The air's torque about the hinge of one wing, projected on its stroke and rotation
    axes: (Q_φ, Q_ψ) of (M2), from its force and torque about O."""
    hinge = hinge_of(side, g)
    about_hinge = sub(torque, cross(hinge, force))
    return -side * about_hinge[2], side * dot(axes[0], about_hinge)
