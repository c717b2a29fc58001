"""The reaction on the body of the wings' prescribed motion (docs/flapping-model.md).

Each wing has two moving parts (``[vehicle.flapping.leading_edge]`` and ``.membrane``): the
spar turns with the stroke, about the axis −s e_z through the hinge, the membrane also with
the rotation about s e_span (:mod:`.frames`). A part of mass m, centre ρ from the hinge and
inertia I about its centre (principal along its span, chord and normal axes) turns at Ω with
Ω̇ relative to the body:

    spar:      Ω = −s φ̇ e_z,                 Ω̇ = −s φ̈ e_z
    membrane:  Ω = −s φ̇ e_z + s ψ̇ e_span,    Ω̇ = −s φ̈ e_z + s ψ̈ e_span + s ψ̇ φ̇ e_φ

Its centre accelerates at a = Ω̇ × ρ + Ω × (Ω × ρ), and it pushes on the body with

    F = −m a,   τ = −(p_h + ρ) × m a − (I Ω̇ + Ω × I Ω)                                 (I1)

(torque about the centre of mass). The rigid-body plant carries the parts' mass and inertia
in its totals; what it neglects are the terms of the body's own rotation in the parts'
motion (Coriolis, 2m ω × v: of relative size |ω|/|φ̇|, about 1 % at 2 rad/s) and the swing of
the centre of mass (the moving parts are 12 % of the mass).
"""
from numba import njit

from ...linalg3 import add, cross, dot, scale
from .layout import (G_MEMBRANE_CENTRE, G_MEMBRANE_INERTIA, G_MEMBRANE_MASS, G_SPAR_CENTRE,
                     G_SPAR_INERTIA, G_SPAR_MASS)


@njit(cache=True, error_model="numpy")
def _along(axes, values):
    """Σ values_i axes_i: a vector given by its components on three orthonormal axes."""
    return add(add(scale(values[0], axes[0]), scale(values[1], axes[1])),
               scale(values[2], axes[2]))


@njit(cache=True, error_model="numpy")
def _part_reaction(axes, mass, centre, inertia, hinge, rate, accel):
    """(I1) for one part: ``axes`` its (span, chord, normal), ``centre`` and ``inertia``
    components on them."""
    rho = _along(axes, centre)
    a = add(cross(accel, rho), cross(rate, cross(rate, rho)))
    ma = scale(-mass, a)
    i_rate = _along(axes, (inertia[0] * dot(axes[0], rate), inertia[1] * dot(axes[1], rate),
                           inertia[2] * dot(axes[2], rate)))
    i_accel = _along(axes, (inertia[0] * dot(axes[0], accel), inertia[1] * dot(axes[1], accel),
                            inertia[2] * dot(axes[2], accel)))
    torque = add(cross(add(hinge, rho), ma), scale(-1.0, add(i_accel, cross(rate, i_rate))))
    return ma, torque


@njit(cache=True, error_model="numpy")
def wing_inertial_reaction(side, angles, axes, hinge, g):
    """Force and torque (about the centre of mass), body frame, that one wing's spar and
    membrane exert on the body by their motion, (I1); arguments as
    :func:`~.aerodynamics.wing_aerodynamics`."""
    _, dphi, ddphi, _, dpsi, ddpsi = angles
    span, tangent, chord, normal = axes
    vertical = (0.0, 0.0, 1.0)
    stroke_rate = (0.0, 0.0, -side * dphi)
    stroke_accel = (0.0, 0.0, -side * ddphi)
    f1, t1 = _part_reaction((span, vertical, tangent), g[G_SPAR_MASS],
                            (g[G_SPAR_CENTRE], g[G_SPAR_CENTRE + 1], g[G_SPAR_CENTRE + 2]),
                            (g[G_SPAR_INERTIA], g[G_SPAR_INERTIA + 1], g[G_SPAR_INERTIA + 2]),
                            hinge, stroke_rate, stroke_accel)
    rate = add(stroke_rate, scale(side * dpsi, span))
    accel = add(add(stroke_accel, scale(side * ddpsi, span)), scale(side * dpsi * dphi, tangent))
    f2, t2 = _part_reaction(
        (span, chord, normal), g[G_MEMBRANE_MASS],
        (g[G_MEMBRANE_CENTRE], g[G_MEMBRANE_CENTRE + 1], g[G_MEMBRANE_CENTRE + 2]),
        (g[G_MEMBRANE_INERTIA], g[G_MEMBRANE_INERTIA + 1], g[G_MEMBRANE_INERTIA + 2]),
        hinge, rate, accel)
    return add(f1, f2), add(t1, t2)
