"""Quasi-steady blade-element aerodynamics of one wing (docs/flapping-model.md).

A blade element at distance r from the hinge along the span moves, relative to still air
and in the body frame, at

    v(r) = V0 + r V1,   V0 = ν + ω × p_h,   V1 = ω × e_span + φ̇ e_φ               (A1)

(ν, ω the body's velocity and rate, p_h the hinge from the centre of mass; the rotation ψ̇
moves the chord about the leading edge, which is the span axis, and enters through the
rotational terms only). Its components along the wing normal and the chord (the spanwise one
is dropped) are U_n = U_n1 r + U_n0 and U_c = U_c1 r + U_c0, so that

    |U|² = a2 r² + a1 r + a0,  a2 = U_n1² + U_c1²,  a1 = 2(U_n1 U_n0 + U_c1 U_c0),
                               a0 = U_n0² + U_c0²                                      (A2)

The angle of attack is taken at the centre of pressure of a still body, r_cp = R r̂33/r̂22, as
in Flappy's Wing.cpp (Fei et al. 2019): α = atan2(|U_n|, −U_c) ∈ [0, π] (α < π/2 when the
leading edge leads). With ∫ c r^k dr = c̄ R^(k+1) r̂kk and ∫ c² r^k dr = c̄² R^(k+1) ẑk, the
normal force, its spanwise moment about the hinge and its chordwise moment about the leading
edge are the blade-element integrals of ½ρ C_N(α) c |U|² (Flappy's Wing.cpp):

    F_N = ½ρ c̄ C_N (a2 R³ r̂22 + a1 R² r̂11 + a0 R r̂00)                                (A3)
    S_N = ½ρ c̄ C_N (a2 R⁴ r̂33 + a1 R³ r̂22 + a0 R² r̂11)                                (A4)
    M_N = ½ρ c̄² C_N d_cp (a2 R³ ẑ2 + a1 R² ẑ1 + a0 R ẑ0)                               (A5)

along −sign(U_n) n (against the wing's normal motion). (A4) is Flappy's F_N r_cp when the body
is still (a1 = a0 = 0) and the exact blade-element moment otherwise.

    C_N = 1.8 sin 2α cos α + 1.95 sin α − 1.5 cos 2α sin α          (Flappy's Wing.cpp)  (A6)
    C_N = C_L cos α + C_D sin α, C_L = 0.225 + 1.58 sin(2.13α − 7.20°),
          C_D = 1.92 − 1.55 cos(2.04α − 9.82°), α in degrees   (Dickinson et al. 1999)   (A7)
    d_cp = 0.46 − 0.332 cos α − 0.037 cos 3α − 0.013 cos 5α          (Flappy's Wing.cpp)  (A8)

The wing's rate about its span relative to the air is Ω_ψ = ψ̇ + s ω·e_span, and a plate
pitching about its leading edge is damped by the torque (Flappy's Wing.cpp)

    M_rd = −⅛ ρ C_rd R c̄⁴ ẑ_rd |Ω_ψ| Ω_ψ   about s e_span, C_rd = 5                    (A9)

Options (off by default). The rotational force of Sane & Dickinson (2002), per unit span
C_rot ρ Ω_ψ c² |U| normal to the wing and in the sense that adds to the translational force
when the rotation raises α; |U(r)| is taken as the projection of v(r) on the direction of the
velocity at r_cp (exact on a still body), at a quarter chord:

    F_rot n,  F_rot = −C_rot ρ Ω_ψ c̄² (u1 R² ẑ1 + u0 R ẑ0),  u_k = (U_nk U_n + U_ck U_c)/|U|  (A10)

The added mass of the plate, per unit span −(ρπ c²/4) d(v·n)/dt at mid-chord (Sane &
Dickinson 2002), for the wing's motion relative to the body:

    d(v·n)/dt = r (φ̈ cos ψ − φ̇ ψ̇ sin ψ) + (c/2) ψ̈                                    (A11)

Both are integrated with the moments ẑk, ĉk = ∫ c³ r^k dr / (c̄³ R^(k+1)) and ẑ_rd.
"""
import math

from numba import njit

from ...linalg3 import add, cross, dot, scale
from .layout import (G_ADDED_MASS, G_CHORD, G_COEFFICIENTS, G_CRD, G_CROT, G_CUBE, G_LENGTH,
                     G_RADIUS, G_RHO, G_ROTATIONAL, G_ZCP, G_ZRD)


@njit(cache=True, error_model="numpy")
def normal_coefficient(s, c, kind):
    """C_N(α) of s = sin α, c = cos α: (A6) for ``kind`` 0 (Flappy), (A7) for 1 (Dickinson et
    al. 1999), both even about α = π/2."""
    if kind == 0:
        return 3.6 * s * c * c + 1.95 * s - 1.5 * (c * c - s * s) * s
    a = math.atan2(s, abs(c))
    deg = math.degrees(a)
    lift = 0.225 + 1.58 * math.sin(math.radians(2.13 * deg - 7.20))
    drag = 1.92 - 1.55 * math.cos(math.radians(2.04 * deg - 9.82))
    return max(lift * math.cos(a) + drag * math.sin(a), 0.0)


@njit(cache=True, error_model="numpy")
def pressure_centre(c):
    """d_cp(α) of (A8) of c = cos α: the chordwise centre of pressure from the leading edge, in
    chords."""
    c2 = c * c
    return 0.46 - 0.332 * c - 0.037 * c * (4.0 * c2 - 3.0) \
        - 0.013 * c * (16.0 * c2 * c2 - 20.0 * c2 + 5.0)


@njit(cache=True, error_model="numpy")
def wing_aerodynamics(side, angles, axes, hinge, nu, omega, g):
    """Aerodynamic force and torque (about the centre of mass), body frame, of one wing.

    Parameters
    ----------
    side : float
        −1.0 left, +1.0 right.
    angles : tuple
        ``(φ, φ̇, φ̈, ψ, ψ̇, ψ̈)`` (:func:`~.kinematics.wing_angles`), rad, rad/s, rad/s².
    axes : tuple
        ``(e_span, e_φ, e_c, n)`` at these angles (:func:`~.frames.wing_axes`).
    hinge : tuple
        p_h, the hinge from the centre of mass, m.
    nu, omega : tuple or array
        The body's velocity (m/s) and angular rate (rad/s) in the body frame.
    g : ndarray
        The geometry (:func:`~.layout.pack_geometry`).

    Returns
    -------
    (force, torque) : tuples, N and N m.
    """
    _, dphi, ddphi, _, dpsi, ddpsi = angles
    span, tangent, chord, normal = axes
    rho, R, cbar = g[G_RHO], g[G_LENGTH], g[G_CHORD]
    r00, r11, r22, r33 = g[G_RADIUS], g[G_RADIUS + 1], g[G_RADIUS + 2], g[G_RADIUS + 3]
    z0, z1, z2 = g[G_ZCP], g[G_ZCP + 1], g[G_ZCP + 2]
    w = (omega[0], omega[1], omega[2])
    v0 = add((nu[0], nu[1], nu[2]), cross(w, hinge))                          # (A1)
    v1 = add(cross(w, span), scale(dphi, tangent))
    un0, un1, uc0, uc1 = dot(v0, normal), dot(v1, normal), dot(v0, chord), dot(v1, chord)
    rcp = R * r33 / r22
    un, uc = un1 * rcp + un0, uc1 * rcp + uc0
    speed = math.sqrt(un * un + uc * uc)             # α = atan2(|U_n|, −U_c) at r_cp
    sin_a, cos_a = (abs(un) / speed, -uc / speed) if speed > 0.0 else (0.0, 1.0)
    a2 = un1 * un1 + uc1 * uc1                                                # (A2)
    a1 = 2.0 * (un1 * un0 + uc1 * uc0)
    a0 = un0 * un0 + uc0 * uc0
    q = 0.5 * rho * normal_coefficient(sin_a, cos_a, int(g[G_COEFFICIENTS])) * cbar
    if un > 0.0:
        q = -q
    elif un == 0.0:
        q = 0.0
    R2, R3 = R * R, R * R * R
    normal_force = q * (a2 * R3 * r22 + a1 * R2 * r11 + a0 * R * r00)         # (A3)
    span_moment = q * (a2 * R3 * R * r33 + a1 * R3 * r22 + a0 * R2 * r11)     # (A4)
    chord_moment = q * cbar * pressure_centre(cos_a) * (a2 * R3 * z2 + a1 * R2 * z1
                                                        + a0 * R * z0)       # (A5)
    rate = dpsi + side * dot(w, span)
    if g[G_ROTATIONAL] != 0.0:                                                # (A10)
        if speed > 0.0:
            u1, u0 = (un1 * un + uc1 * uc) / speed, (un0 * un + uc0 * uc) / speed
            k = -g[G_CROT] * rho * rate * cbar * cbar
            normal_force += k * (u1 * R2 * z1 + u0 * R * z0)
            span_moment += k * (u1 * R3 * z2 + u0 * R2 * z1)
            chord_moment += 0.25 * k * cbar * (u1 * R2 * g[G_CUBE + 1] + u0 * R * g[G_CUBE])
    if g[G_ADDED_MASS] != 0.0:                                                # (A11)
        accel = ddphi * chord[2] + dphi * dpsi * normal[2]        # cos ψ, −sin ψ
        k = -0.25 * math.pi * rho
        c2, c3 = cbar * cbar, cbar * cbar * cbar
        normal_force += k * (accel * c2 * R2 * z1 + 0.5 * ddpsi * c3 * R * g[G_CUBE])
        span_moment += k * (accel * c2 * R3 * z2 + 0.5 * ddpsi * c3 * R2 * g[G_CUBE + 1])
        chord_moment += k * (0.5 * accel * c3 * R2 * g[G_CUBE + 1]
                             + 0.25 * ddpsi * c3 * cbar * R * g[G_ZRD])
    force = scale(normal_force, normal)
    damping = -0.125 * rho * g[G_CRD] * R * cbar ** 4 * g[G_ZRD] * abs(rate) * rate   # (A9)
    torque = add(add(cross(hinge, force), scale(span_moment, cross(span, normal))),
                 add(scale(chord_moment, cross(chord, normal)), scale(side * damping, span)))
    return force, torque
