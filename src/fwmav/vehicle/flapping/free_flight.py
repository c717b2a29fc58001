"""The flapping vehicle in free flight: the air on the wings and the multibody motion
(:mod:`.multibody`) of torso and wings, one call per right-hand side, shared by the
prescribed (:mod:`.plant`) and the motor-driven (:mod:`.motor`) wings.

Both plants move the body themselves (``Plant.moves_body``): they receive the disturbance
``d`` (the torque D_r in body axes and the force D_t in the inertial frame, (80)) and give
the torso's angular acceleration ω̇ (body axes) and the inertial acceleration q̈_t of its
point O, the vehicle's centre of mass with the wings at rest. The wings' aerodynamic wrench
(:mod:`.aerodynamics`, with the body's velocity and rate in the blade velocities), the
disturbance and gravity act on the system of (M2).

Every evaluation also writes the plant's recorded outputs (:data:`OUTPUTS`): the wings'
angles, the air's wrench and the system's centre of mass.
"""
from numba import njit

from ...components import Param
from ...linalg3 import add, mtv, mv
from ..kinematics import euler_rate_matrix_t, rotation_inertial_from_body_t
from .aerodynamics import wing_aerodynamics
from .frames import wing_axes
from .layout import G_MEMBRANE_MASS, G_SPAR_MASS, G_TORSO_MASS
from .multibody import SIZE, hinge_of, joint_torques

#: The outputs a flapping plant records at each output instant, with their units.
OUTPUTS = (("stroke_left", "rad"), ("stroke_right", "rad"), ("rotation_left", "rad"),
           ("rotation_right", "rad"),
           ("F_aero_x", "N"), ("F_aero_y", "N"), ("F_aero_z", "N"),
           ("M_aero_x", "N m"), ("M_aero_y", "N m"), ("M_aero_z", "N m"),
           ("com_x", "m"), ("com_y", "m"), ("com_z", "m"))
OUTPUT_COUNT = len(OUTPUTS)
#: The scratch a free-flight plant declares besides its wingbeat's: the arrays of (M2), the
#: recorded outputs and the next reversal (where the loop stops its steps).
SCRATCH = {"load": Param(SIZE, "the generalised forces of (M2)"),
           "system": Param((SIZE, SIZE), "the mass matrix of (M2)"),
           "bias": Param(SIZE, "h of (M2), then the solution"),
           "outputs": Param(OUTPUT_COUNT, "the recorded outputs (free_flight.OUTPUTS)"),
           "next_break": Param((), "the next reversal, s (where the loop stops its steps)")}
_J = njit(cache=True, error_model="numpy", inline="always")


@_J
def air_on_wings(left, right, nu, omega, g, load):
    """The air's wrench on both wings at the angles ``left`` and ``right`` (φ, φ̇, φ̈, ψ, ψ̇,
    ψ̈ each), torque about O then force, body axes, into ``load[0:6]``; the air's torques on
    the joints (Q_φ, Q_ψ per wing) into ``load[6:10]``."""
    for k in range(10):
        load[k] = 0.0
    for w in range(2):
        side = 2.0 * w - 1.0
        angles = left if w == 0 else right
        axes = wing_axes(side, angles[0], angles[3])
        force, torque = wing_aerodynamics(side, angles, axes, hinge_of(side, g), nu, omega, g)
        q_phi, q_psi = joint_torques(side, axes, force, torque, g)
        for k in range(3):
            load[k] += torque[k]
            load[3 + k] += force[k]
        load[6 + 2 * w] += q_phi
        load[7 + 2 * w] += q_psi


@_J
def body_state(x, trig):
    """The velocity ν = R_IBᵀ ẋ_t of O and the rate ω = T(q_r) q̇_r (1) in body axes, and
    R_IB, of the plant state ``x``."""
    r_ib = rotation_inertial_from_body_t(trig)
    nu = mtv(r_ib, (x[9], x[10], x[11]))
    omega = mv(euler_rate_matrix_t(trig), (x[3], x[4], x[5]))
    return nu, omega, r_ib


@_J
def add_disturbance(load, r_ib, d):
    """The disturbance (80) on the torso's rows of ``load``: D_r as it is, D_t turned into
    body axes (both act at O)."""
    force = mtv(r_ib, (d[3], d[4], d[5]))
    for k in range(3):
        load[k] += d[k]
        load[3 + k] += force[k]


@_J
def record_air(outputs, phi_left, phi_right, psi_left, psi_right, load):
    """The wings' angles and the air's wrench (``load[0:6]``, before any other load) into the
    recorded outputs (:data:`OUTPUTS`)."""
    outputs[0], outputs[1], outputs[2], outputs[3] = phi_left, phi_right, psi_left, psi_right
    for k in range(3):
        outputs[4 + k] = load[3 + k]
        outputs[7 + k] = load[k]


@_J
def record_centre(outputs, x, r_ib, first, mass):
    """The system's centre of mass O + R_IB S / m into the recorded outputs."""
    offset = mv(r_ib, first)
    for k in range(3):
        outputs[10 + k] = x[6 + k] + offset[k] / mass


@_J
def inertial_acceleration(r_ib, relative, gravity):
    """q̈_t = R_IB (a − g_B) + g e_z: the inertial acceleration of O from the solution of
    (M2) without gravity (z down, eq. 63)."""
    return add(mv(r_ib, relative), (0.0, 0.0, gravity))


@_J
def total_mass(g):
    """The vehicle's mass, kg: the torso and the four parts."""
    return g[G_TORSO_MASS] + 2.0 * (g[G_SPAR_MASS] + g[G_MEMBRANE_MASS])


@_J
def next_reversal(t, start, frequency, fraction_left, fraction_right):
    """The first stroke reversal of either wing after ``t`` in the wingbeat that started at
    ``start`` (its end, the next front reversal, at the latest): where the prescribed
    stroke's acceleration jumps (K1), and the motors' drive turns."""
    period = 1.0 / frequency
    out = start + period
    for fraction in (fraction_left, fraction_right):
        at = start + fraction * period
        if t < at < out:
            out = at
    return out
