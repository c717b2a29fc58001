"""The wrench of the two flapping wings on the body: one compiled call for a plant's
right-hand side (docs/flapping-model.md).

    w(t) = Σ_wings [aerodynamic wrench (A3)–(A11)] + [reaction of the wings' motion on a
           torso held still, :func:`~.multibody.fixed_reaction`]

in fwmav's body frame (x forward, y right, z down), force in N, torque in N m about the centre
of mass. The body's velocity and rate enter the blade velocity (A1), so the flapping
counter-force and counter-torque (the damping of body motion by the wings) come out of the
model; no damping is added to it.

A plant calls::

    geometry = pack_geometry(vehicle)                      # once
    cycle = cycle_from_commands(t0, f, amplitude, ...)     # at each front reversal
    body_wrench(t, cycle, nu, omega, geometry, out)        # in its right-hand side

``body_wrench`` allocates nothing: it writes ``out[0:6]`` = (Fx, Fy, Fz, Mx, My, Mz).
"""
import numpy as np
from numba import njit

from .aerodynamics import wing_aerodynamics
from .frames import wing_axes
from .kinematics import wing_angles
from .layout import (C_FREQUENCY, C_LEFT, C_RIGHT, C_START, G_INERTIAL, W_AMPLITUDE, W_BIAS,
                     W_FRACTION, W_PHASE, W_PITCH, W_SHARPNESS)
from .multibody import SIZE, fixed_reaction, hinge_of


@njit(cache=True, error_model="numpy", inline="always")
def cycle_angles(t, cycle, base):
    """``(φ, φ̇, φ̈, ψ, ψ̇, ψ̈)`` at ``t`` of the wing whose block of ``cycle`` is ``base``."""
    return wing_angles(t - cycle[C_START], cycle[C_FREQUENCY], cycle[base + W_AMPLITUDE],
                       cycle[base + W_BIAS], cycle[base + W_FRACTION], cycle[base + W_PITCH],
                       cycle[base + W_SHARPNESS], cycle[base + W_PHASE])


@njit(cache=True, error_model="numpy")
def _wing_wrench(side, base, t, cycle, nu, omega, g):
    """The air's force and torque on one wing; ``base`` is its block of ``cycle``."""
    angles = cycle_angles(t, cycle, base)
    axes = wing_axes(side, angles[0], angles[3])
    return wing_aerodynamics(side, angles, axes, hinge_of(side, g), nu, omega, g)


@njit(cache=True, error_model="numpy")
def air_wrench(t, cycle, nu, omega, geometry, out):
    """The air's wrench on both wings at ``t`` (arguments as :func:`body_wrench`)."""
    fl, ml = _wing_wrench(-1.0, C_LEFT, t, cycle, nu, omega, geometry)
    fr, mr = _wing_wrench(1.0, C_RIGHT, t, cycle, nu, omega, geometry)
    out[0], out[1], out[2] = fl[0] + fr[0], fl[1] + fr[1], fl[2] + fr[2]
    out[3], out[4], out[5] = ml[0] + mr[0], ml[1] + mr[1], ml[2] + mr[2]
    return out


@njit(cache=True, error_model="numpy")
def body_wrench(t, cycle, nu, omega, geometry, out):
    """The wrench of both wings on a body moving at ``nu``, ``omega`` whose torso the wings'
    motion does not move (held, as on a force sensor): the air's, and the reaction of the
    wings' motion on a still torso; writes and returns ``out``.

    Parameters
    ----------
    t : float
        Time, s; the wingbeat of ``cycle`` started at ``cycle[C_START]`` (a later ``t`` wraps
        into it, periodically).
    cycle : ndarray, shape (CYCLE_SIZE,)
        The current wingbeat's kinematic parameters (:data:`~.layout.CYCLE`).
    nu, omega : ndarray, shape (3,), or tuples
        The body's velocity (m/s) and angular rate (rad/s), body frame.
    geometry : ndarray, shape (GEOMETRY_SIZE,)
        :func:`~.layout.pack_geometry` of the vehicle.
    out : ndarray, shape (≥ 6,)
        Receives (Fx, Fy, Fz, Mx, My, Mz), N and N m, body frame, about the centre of mass.
    """
    air_wrench(t, cycle, nu, omega, geometry, out)
    if geometry[G_INERTIAL] != 0.0:
        left, right = cycle_angles(t, cycle, C_LEFT), cycle_angles(t, cycle, C_RIGHT)
        wings = (left[0], left[1], left[3], left[4], right[0], right[1], right[3], right[4])
        accel = (left[2], left[5], right[2], right[5])
        torque, force = fixed_reaction(wings, accel, geometry, np.empty((SIZE, SIZE)),
                                       np.empty(SIZE))
        for k in range(3):
            out[k] += force[k]
            out[3 + k] += torque[k]
    return out
