"""The tethered experiment: the body held fixed in still air, the wings flapping.

The wrench of a wingbeat is periodic; its mean over a wingbeat is what a force-torque sensor
under a tethered robot reports after averaging, and what the averaged rigid-body model takes
as the control input (docs/flapping-model.md, "Tethered mode").

The mean is integrated by composite Gauss–Legendre quadrature (4 nodes per panel) on the
pieces of the wingbeat between its reversals, [0, σ_a T], [σ_a T, σ_b T], [σ_b T, T] (σ_a ≤ σ_b
the two wings' fractions): within each piece the wrench is smooth but for the kink of the
rotational damping |ψ̇|ψ̇ where ψ̇ = 0. The wing flips within a phase of about 1/C of the
reversal, so the panels grow with the sharpness C: 64 per piece up to C = 4, doubled for each
doubling of C beyond (:func:`panels_for`). Doubling them then changes the mean by less than
1e-10 of its size for C up to 50 (tests/vehicle/flapping/test_tethered.py checks < 1e-6).
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .layout import (C_FREQUENCY, C_LEFT, C_RIGHT, C_START, W_FRACTION, W_SHARPNESS,
                     cycle_from_commands, flapping_table, pack_geometry)
from .wrench import air_wrench, body_wrench, cycle_angles

PANELS = 64
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(4)


@njit(cache=True, error_model="numpy")
def cycle_mean(cycle, geometry, panels, nodes, weights, out, nu, omega):
    """Mean wrench over the wingbeat of ``cycle`` into ``out[0:6]``, on a body that moves at
    the velocity ``nu`` and rate ``omega`` (body frame) throughout; zeros: held fixed. The
    air's alone: the reaction of the wings' periodic motion on a still torso has no mean
    (it is minus the rate of change of the parts' momentum)."""
    period = 1.0 / cycle[C_FREQUENCY]
    a = min(cycle[C_LEFT + W_FRACTION], cycle[C_RIGHT + W_FRACTION]) * period
    b = max(cycle[C_LEFT + W_FRACTION], cycle[C_RIGHT + W_FRACTION]) * period
    w = np.zeros(6)
    for k in range(6):
        out[k] = 0.0
    edges = (0.0, a, b, period)
    for piece in range(3):
        lo, hi = edges[piece], edges[piece + 1]
        if hi <= lo:
            continue
        h = (hi - lo) / panels
        for p in range(panels):
            mid = lo + (p + 0.5) * h
            for j in range(nodes.size):
                air_wrench(cycle[C_START] + mid + 0.5 * h * nodes[j], cycle, nu, omega,
                           geometry, w)
                for k in range(6):
                    out[k] += 0.5 * h * weights[j] * w[k]
    for k in range(6):
        out[k] /= period
    return out


@njit(cache=True, error_model="numpy")
def wrench_series(times, cycle, geometry, out):
    """The wrench on a fixed body at each of ``times``, into the rows of ``out``."""
    zero = np.zeros(3)
    for i in range(times.size):
        body_wrench(times[i], cycle, zero, zero, geometry, out[i])
    return out


def panels_for(cycle):
    """Panels per piece of the wingbeat for the sharper of the two wings' rotations."""
    sharpness = max(cycle[C_LEFT + W_SHARPNESS], cycle[C_RIGHT + W_SHARPNESS])
    return PANELS * 2 ** max(0, math.ceil(math.log2(sharpness / 4.0)))


def mean_wrench(cycle, geometry, panels=None):
    """The mean wrench (6,) over the wingbeat ``cycle`` of a fixed body (N, N m; body frame,
    about the centre of mass); ``panels`` per piece, by default :func:`panels_for`."""
    panels = panels_for(cycle) if panels is None else panels
    return cycle_mean(cycle, geometry, panels, _NODES, _WEIGHTS, np.empty(6), (0.0, 0.0, 0.0),
                      (0.0, 0.0, 0.0))


@dataclass(frozen=True)
class TetheredResult:
    """What a tethered run measured.

    Attributes
    ----------
    means : ndarray, shape (cycles, 6)
        Mean wrench of each wingbeat (Fx, Fy, Fz, Mx, My, Mz), N and N m, body frame, about
        the centre of mass.
    t : ndarray, shape (samples,)
        Times of the last wingbeat, s.
    wrench : ndarray, shape (samples, 6)
        The wrench at ``t``.
    cycle : ndarray
        The wingbeat parameters (:data:`~.layout.CYCLE`) of the last wingbeat.
    """
    means: np.ndarray
    t: np.ndarray
    wrench: np.ndarray
    cycle: np.ndarray


def tethered(vehicle, amplitude, pitch_amplitude, sharpness, *, bias=0.0, differential=0.0,
             split_cycle=0.0, phase=0.0, frequency=None, cycles=1, samples=400,
             panels=None):
    """Flap the wings of ``vehicle`` (a :class:`~fwmav.vehicle.model.Vehicle` with a
    ``[vehicle.flapping]`` table) on a fixed body.

    Angles in rad; ``frequency`` in Hz (default: the vehicle's); the commands as in
    :func:`~.layout.cycle_from_commands`, the same in every wingbeat. Returns a
    :class:`TetheredResult` with ``cycles`` wingbeat means and ``samples`` instants of the
    last wingbeat.
    """
    table = flapping_table(vehicle)
    geometry = pack_geometry(table)
    f = table.wingbeat_frequency if frequency is None else frequency
    means = np.empty((cycles, 6))
    for k in range(cycles):
        cycle = cycle_from_commands(k / f, f, amplitude, pitch_amplitude, sharpness,
                                    differential=differential, bias=bias,
                                    split_cycle=split_cycle, phase=phase)
        means[k] = mean_wrench(cycle, geometry, panels)
    t = cycle[C_START] + np.arange(samples) / (samples * f)
    wrench = wrench_series(t, cycle, geometry, np.empty((samples, 6)))
    return TetheredResult(means, t, wrench, cycle)


def free_mean(vehicle, cycle, samples=2000):
    """The air's mean wrench over the wingbeat ``cycle`` on a free body in its periodic motion,
    to first order: the body moves as the held torso's wrench shakes it
    (:func:`~.motor_allocation.body_oscillation`), its velocity and rate enter the blade
    velocities, and the air's force is turned into the frame of the body's mean attitude
    (the torque stays in the body's). Force and torque (6,), N and N m. On a held torso the
    mean is :func:`mean_wrench`'s; free, the body recoils against the wings and lowers
    their airspeed (docs/flapping-model.md, "Free flight against tethered")."""
    from ..kinematics import euler_rate_matrix, rotation_inertial_from_body
    from .motor_allocation import body_oscillation
    geometry = pack_geometry(vehicle)
    f = cycle[C_FREQUENCY]
    t = cycle[C_START] + np.arange(samples) / (samples * f)
    held = wrench_series(t, cycle, geometry, np.empty((samples, 6)))
    motion = body_oscillation(held, f, vehicle.mass, vehicle.inertia)
    total, w = np.zeros(6), np.empty(6)
    for i in range(samples):
        q, dq = motion[i, 0:3], motion[i, 3:6]
        r = rotation_inertial_from_body(q)
        air_wrench(t[i], cycle, r.T @ motion[i, 9:12], euler_rate_matrix(q) @ dq, geometry, w)
        total[:3] += r @ w[:3]
        total[3:] += w[3:]
    return total / samples


def aerodynamic_power(vehicle, cycle, samples=4000):
    """The mean power the wings of ``vehicle`` spend on the air over the wingbeat ``cycle``
    on a held body, W, as ``(stroke, rotation)``: −⟨Q_φ φ̇⟩ and −⟨Q_ψ ψ̇⟩ over both wings, the
    air's torques about the hinges on the joints against their rates (midpoint rule over
    ``samples`` instants). Their sum is the aerodynamic power."""
    from .free_flight import air_on_wings
    geometry = pack_geometry(vehicle)
    f = cycle[C_FREQUENCY]
    zero, load = np.zeros(3), np.empty(10)
    stroke = rotation = 0.0
    for t in cycle[C_START] + (np.arange(samples) + 0.5) / (samples * f):
        left, right = cycle_angles(t, cycle, C_LEFT), cycle_angles(t, cycle, C_RIGHT)
        air_on_wings(left, right, zero, zero, geometry, load)       # joint torques in 6:10
        stroke -= load[6] * left[1] + load[8] * right[1]
        rotation -= load[7] * left[4] + load[9] * right[4]
    return stroke / samples, rotation / samples
