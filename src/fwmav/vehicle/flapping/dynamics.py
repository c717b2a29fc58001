"""Dynamic kinematics: each wing's stroke driven by its motor through a spring, its rotation
passive between stops (docs/flapping-model.md, "Dynamic kinematics").

Each wing has two degrees of freedom, q = (φ, ψ) (:mod:`.frames`), and the state
x = (φ, φ̇, ψ, ψ̇) per wing, left then right. They are the joints of the vehicle's tree
(:mod:`.multibody`): on a torso held still (tethered) their accelerations are the joints'
rows of (M2), M_jj q̈ = Q − h_j, with the motor's rotor as an armature N² η J_rotor on the
stroke (as Flappy's actuator model has it, and MuJoCo's joint armature); in free flight
they are solved with the torso's (:mod:`.motor`).

The generalised forces (D2): the aerodynamic torque about the hinge (:mod:`.aerodynamics`)
projected on the stroke axis −s e_z and on the rotation axis s e_span; on the stroke the
motor through its gear, as Flappy's actuator (Fei et al. 2019) applies the efficiency η to
all of the motor's torque,

    Q_φ = N η [K_t i − b N φ̇ − f tanh(φ̇/ε)] − k φ,   i = (V − N K_t φ̇)/R            (D1)

(ε = 0.5 rad/s, 0.2 % of the peak stroke rate: Coulomb friction made smooth) and the spring;
on the rotation the stops: at a depth d = |ψ| − ψ_s > 0, −sign(ψ) k_s d − c_s min(d/d_0, 1) ψ̇
(d_0 = 0.01 rad: the damping grows from zero at contact, so the torque stays continuous).
The drive voltage of a wing in a wingbeat is Flappy's: V = V0 + V_a cos θ, θ the stroke phase
(K1) of :mod:`.kinematics` with its fraction σ.

What is left out: the added mass (it would enter the mass matrix) and the gyroscopic torque
of the rotor's own spin on the body (the armature carries its inertia on the stroke only).
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ...errors import ConfigError
from ...linalg3 import add
from .aerodynamics import wing_aerodynamics
from .frames import wing_axes
from .kinematics import stroke_phase
from .layout import G_ADDED_MASS, G_INERTIAL, flapping_table, offsets, pack_geometry
from .multibody import (SIZE, assemble, fixed_base_motion, fixed_reaction, hinge_of,
                        joint_torques)

ACTUATOR = (
    ("RESISTANCE", 1, "ohm"), ("TORQUE_CONSTANT", 1, "N m/A"), ("GEAR", 1, "N"),
    ("EFFICIENCY", 1, "η"), ("ROTOR_INERTIA", 1, "kg m^2 at the motor"),
    ("DAMPING", 1, "N m s/rad at the motor"), ("FRICTION", 1, "N m at the motor"),
    ("SPRING", 1, "N m/rad at the wing"), ("STOP", 1, "rad, ψ_s"),
    ("STOP_STIFFNESS", 1, "N m/rad"), ("STOP_DAMPING", 1, "N m s/rad"),
)
#: One wingbeat of the drive: start, frequency, then per wing (left, right) DRIVE_WING.
DRIVE_WING = (("VOLTAGE", 1, "V_a, V"), ("BIAS", 1, "V0, V"), ("FRACTION", 1, "σ"))
DRIVE = (("START", 1, "s"), ("FREQUENCY", 1, "Hz"), ("LEFT", 3, "DRIVE_WING"),
         ("RIGHT", 3, "DRIVE_WING"))
ACTUATOR_OFFSET, ACTUATOR_SIZE = offsets(ACTUATOR)
DRIVE_OFFSET, DRIVE_SIZE = offsets(DRIVE)
(A_R, A_KT, A_GEAR, A_EFF, A_ROTOR, A_DAMPING, A_FRICTION, A_SPRING, A_STOP, A_STOP_K,
 A_STOP_C) = ACTUATOR_OFFSET.values()
D_START, D_FREQUENCY, D_LEFT, D_RIGHT = DRIVE_OFFSET.values()
FRICTION_RATE = 0.5
#: Wingbeats integrated by one compiled call while the tethered drive settles (about 0.06 s).
SETTLE_CHUNK = 10
STOP_DEPTH = 0.01


def pack_actuator(vehicle):
    """The actuator array (:data:`ACTUATOR`) of a vehicle with ``[vehicle.flapping.actuator]``."""
    table = flapping_table(vehicle)
    a = table.actuator
    if a is None:
        raise ConfigError(f"vehicle {vehicle.name}: has no [vehicle.flapping.actuator] table, "
                          f"so its wings can only follow prescribed kinematics")
    return np.array([a.resistance, a.torque_constant, a.gear_ratio, a.efficiency,
                     a.rotor_inertia, a.damping, a.friction, a.stroke_spring,
                     table.rotation_limit, a.stop_stiffness, a.stop_damping])


def pack_drive(start, frequency, voltage, *, differential=0.0, bias=0.0, split_cycle=0.0):
    """A wingbeat of the drive (:data:`DRIVE`): amplitude ``voltage`` ± ``differential``/2
    (left +), the same ``bias``, fractions 0.5 ∓ ``split_cycle`` (left −), all in V but the
    last."""
    return np.array([start, frequency, voltage + 0.5 * differential, bias, 0.5 - split_cycle,
                     voltage - 0.5 * differential, bias, 0.5 + split_cycle])


@njit(cache=True, error_model="numpy", inline="always")
def armature(act):
    """N² η J_rotor, kg m²: the rotor's inertia on the stroke (D1)."""
    return act[A_GEAR] * act[A_GEAR] * act[A_EFF] * act[A_ROTOR]


@njit(cache=True, error_model="numpy", inline="always")
def joint_drive(phi, dphi, psi, dpsi, voltage, act):
    """(Q_φ, Q_ψ) of (D1): the motor and spring on the stroke, the stops on the rotation."""
    gear, kt = act[A_GEAR], act[A_KT]
    current = (voltage - gear * kt * dphi) / act[A_R]
    q_phi = (gear * act[A_EFF] * (kt * current - gear * act[A_DAMPING] * dphi
                                  - act[A_FRICTION] * math.tanh(dphi / FRICTION_RATE))
             - act[A_SPRING] * phi)
    q_psi = 0.0
    depth = abs(psi) - act[A_STOP]                 # into the stop
    if depth > 0.0:
        q_psi -= math.copysign(act[A_STOP_K] * depth, psi) \
            + act[A_STOP_C] * min(depth / STOP_DEPTH, 1.0) * dpsi
    return q_phi, q_psi


@njit(cache=True, error_model="numpy", inline="always")
def wings_load(t, x, drive, nu, omega, g, act, load):
    """The joint torques (air, motor, spring, stops) of both wings into ``load[0:4]``; returns
    the air's wrench on them (torque about O, force; body axes)."""
    torque, force = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for w in range(2):
        side, i = 2.0 * w - 1.0, 4 * w
        phi, dphi, psi, dpsi = x[i], x[i + 1], x[i + 2], x[i + 3]
        axes = wing_axes(side, phi, psi)
        f, m = wing_aerodynamics(side, (phi, dphi, 0.0, psi, dpsi, 0.0), axes,
                                 hinge_of(side, g), nu, omega, g)
        a_phi, a_psi = joint_torques(side, axes, f, m, g)
        d_phi, d_psi = joint_drive(phi, dphi, psi, dpsi,
                                   drive_voltage(t, drive, D_LEFT + 3 * w), act)
        load[2 * w], load[2 * w + 1] = a_phi + d_phi, a_psi + d_psi
        torque, force = add(torque, m), add(force, f)
    return torque, force


@njit(cache=True, error_model="numpy")
def drive_voltage(t, drive, base):
    """V = V0 + V_a cos θ of the wing whose block of ``drive`` starts at ``base``."""
    theta, _ = stroke_phase(t - drive[D_START], drive[D_FREQUENCY], drive[base + 2])
    return drive[base + 1] + drive[base] * math.cos(theta)


@njit(cache=True, error_model="numpy", inline="always")
def _held_rates(t, x, drive, g, act, dx, m_sys, h):
    """dx/dt of the wings' state ``x`` on a torso held still into ``dx``; returns the air's
    wrench on the wings (torque about O, force) and the joints' accelerations."""
    zero = (0.0, 0.0, 0.0)
    torque, force = wings_load(t, x, drive, zero, zero, g, act, h)
    fixed_base_motion(x, (h[0], h[1], h[2], h[3]), armature(act), g, m_sys, h)
    accel = (h[0], h[1], h[2], h[3])
    for w in range(2):
        i = 4 * w
        dx[i], dx[i + 1], dx[i + 2], dx[i + 3] = x[i + 1], accel[2 * w], x[i + 3], accel[2 * w + 1]
    return torque, force, accel


@njit(cache=True, error_model="numpy")
def wings_motion(t, x, drive, g, act, dx, out, m_sys, h):
    """dx/dt of the wings' state ``x`` (8,) on a torso held still into ``dx``, and the
    wrench (torque about O, force) of the air and of the wings' motion on it into ``out``
    (6: force, then torque, as :func:`~.wrench.body_wrench`); ``m_sys`` (10 × 10) and ``h``
    (10) scratch. Returns ``out``."""
    torque, force, accel = _held_rates(t, x, drive, g, act, dx, m_sys, h)
    if g[G_INERTIAL] != 0.0:
        m, f = fixed_reaction(x, accel, g, m_sys, h)
        torque, force = add(torque, m), add(force, f)
    for k in range(3):
        out[k] = force[k]
        out[3 + k] = torque[k]
    return out


@njit(cache=True, error_model="numpy")
def wings_rhs(t, x, drive, g, act, dx, m_sys, h):
    """dx/dt of the wings' state ``x`` (8,) = (φ, φ̇, ψ, ψ̇) left then right on a torso held
    still; writes ``dx`` (``m_sys`` and ``h`` scratch, as :func:`wings_motion`)."""
    _held_rates(t, x, drive, g, act, dx, m_sys, h)
    return dx


def energy(x, g, act):
    """Kinetic energy ½ q̇ᵀ M_jj q̇ of the wings on a torso held still (M2), the rotor's
    and the stroke springs', J, of the wings' state ``x`` (8,)."""
    m_sys, h = np.empty((SIZE, SIZE)), np.empty(SIZE)
    x = np.asarray(x, dtype=float)
    assemble((0.0, 0.0, 0.0), x, g, m_sys, h)
    rates = x[[1, 3, 5, 7]]
    j = m_sys[6:, 6:].copy()
    j[0, 0] += armature(act)
    j[2, 2] += armature(act)
    return 0.5 * rates @ j @ rates + 0.5 * act[A_SPRING] * (x[0] ** 2 + x[4] ** 2)


@dataclass(frozen=True)
class DynamicResult:
    """A tethered run of the dynamic kinematics.

    Attributes
    ----------
    t : ndarray (samples,)
        Instants of the last wingbeat, s.
    state : ndarray (samples, 8)
        (φ, φ̇, ψ, ψ̇) of the left then the right wing, rad and rad/s.
    wrench : ndarray (samples, 6)
        The wrench on the body (N, N m; body frame, about the centre of mass).
    mean : ndarray (6,)
        Its mean over the last wingbeat.
    amplitude : ndarray (2,)
        Peak-to-peak stroke of the left and right wing in the last wingbeat, rad.
    means : ndarray (record, 6)
        The mean wrench of each of the last ``record`` wingbeats (the last row is ``mean``).
    amplitudes, biases, rotations : ndarray (record, 2)
        In each of those wingbeats, left and right: the peak-to-peak stroke (the last row is
        ``amplitude``), the middle of the stroke (max φ + min φ)/2 and the peak rotation
        max |ψ|, rad.
    final : ndarray (8,)
        The state at the end of the last wingbeat (the start of the next one).
    """
    t: np.ndarray
    state: np.ndarray
    wrench: np.ndarray
    mean: np.ndarray
    amplitude: np.ndarray
    means: np.ndarray
    amplitudes: np.ndarray
    biases: np.ndarray
    rotations: np.ndarray
    final: np.ndarray


@njit(cache=True, error_model="numpy")
def integrate(x, drive, g, act, t0, step, steps, record, states):
    """Advance the wings' state ``x`` (8,) from ``t0`` by ``steps`` classical Runge–Kutta
    steps of ``step`` s on a fixed body, in place; the last ``record`` states (the one before
    each of the last steps) go into the rows of ``states``."""
    k, y = np.empty((4, 8)), np.empty(8)
    m_sys, h = np.empty((SIZE, SIZE)), np.empty(SIZE)
    nodes = (0.0, 0.5, 0.5, 1.0)
    for n in range(steps):     # one call site of wings_rhs: a quarter of the code to compile
        t = t0 + n * step
        if n >= steps - record:
            for i in range(8):
                states[n - (steps - record), i] = x[i]
        for i in range(8):
            y[i] = x[i]
        for stage in range(4):
            wings_rhs(t + nodes[stage] * step, y, drive, g, act, k[stage], m_sys, h)
            if stage < 3:
                for i in range(8):
                    y[i] = x[i] + nodes[stage + 1] * step * k[stage, i]
        for i in range(8):
            x[i] += step / 6.0 * (k[0, i] + 2.0 * (k[1, i] + k[2, i]) + k[3, i])
    return x


@njit(cache=True, error_model="numpy")
def dynamic_wrench_series(t0, step, states, drive, g, act, out):
    """The wrench of :func:`wings_motion` at ``t0 + i step`` of each state (row i of
    ``states``), into the rows of ``out``."""
    rate, m_sys, h = np.empty(8), np.empty((SIZE, SIZE)), np.empty(SIZE)
    for i in range(states.shape[0]):
        wings_motion(t0 + i * step, states[i], drive, g, act, rate, out[i], m_sys, h)
    return out


def tethered_dynamic(vehicle, voltage, *, differential=0.0, bias=0.0, split_cycle=0.0,
                     frequency=None, cycles=40, steps=4000, record=1, start=None):
    """Drive the wings of ``vehicle`` with the voltage of :func:`pack_drive` on a fixed body,
    from rest (or from the state ``start``, (8,), at t = 0), for ``cycles`` wingbeats of
    ``steps`` Runge–Kutta steps each (the rotation stops ring at about 0.7 kHz; at 4000
    steps per wingbeat, doubling them changes the mean thrust by 1e-5 of itself). The last
    ``record`` wingbeats (at most ``cycles``) are summarised (mean wrench, stroke, rotation),
    the last one returned at every step; each mean is the average over the wingbeat's steps
    (the trapezoidal rule once periodic)."""
    if not 1 <= record <= cycles:
        raise ConfigError(f"record = {record}: must lie in [1, cycles = {cycles}]")
    table = flapping_table(vehicle)
    act = pack_actuator(vehicle)
    g = pack_geometry(table)
    g[G_ADDED_MASS] = 0.0                     # (D2) has no added mass
    f = table.wingbeat_frequency if frequency is None else frequency
    drive = pack_drive(0.0, f, voltage, differential=differential, bias=bias,
                       split_cycle=split_cycle)
    step = 1.0 / (f * steps)
    x = np.zeros(8) if start is None else np.array(start, dtype=float)
    if x.shape != (8,):
        raise ConfigError(f"start has shape {x.shape}: must be (8,), (φ, φ̇, ψ, ψ̇) per wing")
    for k in range(0, cycles - record, SETTLE_CHUNK):   # a Ctrl-C is taken between chunks
        n = min(SETTLE_CHUNK, cycles - record - k)
        integrate(x, drive, g, act, k / f, step, n * steps, 0, np.empty((0, 8)))
    state, wrench = np.empty((steps, 8)), np.empty((steps, 6))
    means, angles = np.empty((record, 6)), np.empty((record, 3, 2))
    for k in range(cycles - record, cycles):
        t0 = k / f
        integrate(x, drive, g, act, t0, step, steps, steps, state)
        dynamic_wrench_series(t0, step, state, drive, g, act, wrench)
        row = k - (cycles - record)
        means[row] = wrench.mean(0)
        phi, psi = state[:, [0, 4]], state[:, [2, 6]]
        angles[row] = np.ptp(phi, axis=0), 0.5 * (phi.max(0) + phi.min(0)), np.abs(psi).max(0)
    t = t0 + np.arange(steps) * step
    return DynamicResult(t, state, wrench, means[-1], angles[-1, 0], means, angles[:, 0],
                         angles[:, 1], angles[:, 2], x.copy())
