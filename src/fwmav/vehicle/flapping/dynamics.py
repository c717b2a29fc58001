"""Dynamic kinematics: each wing's stroke driven by its motor through a spring, its rotation
passive between stops (docs/flapping-model.md, "Dynamic kinematics").

Each wing has two degrees of freedom, q = (φ, ψ) (:mod:`.frames`), and the state
x = (φ, φ̇, ψ, ψ̇) per wing, left then right. With the body held fixed its kinetic energy is
that of the spar turning at −s φ̇ e_z and of the membrane turning at −s φ̇ e_z + s ψ̇ e_span
about the hinge, plus the motor's rotor, N φ̇ (J about the hinge in each part's axes, span,
chord, normal; J_sc = −m a b the membrane's product of span and chord):

    T = ½ J_φ(ψ) φ̇² − J_sc cos ψ φ̇ ψ̇ + ½ J_ss ψ̇²,
    J_φ(ψ) = J_spar + J_cc cos²ψ + J_nn sin²ψ + N² J_rotor                        (D1)

and Lagrange's equations are

    J_φ φ̈ − J_sc cos ψ ψ̈ = Q_φ − J_φ' φ̇ ψ̇ − J_sc sin ψ ψ̇²
    −J_sc cos ψ φ̈ + J_ss ψ̈ = Q_ψ + ½ J_φ' φ̇²,   J_φ' = 2 (J_nn − J_cc) sin ψ cos ψ   (D2)

The generalised forces: the aerodynamic torque about the hinge (:mod:`.aerodynamics`)
projected on the stroke axis −s e_z and on the rotation axis s e_span; on the stroke the
motor, N η K_t i with i = (V − N K_t φ̇)/R, its viscous and Coulomb friction N² b φ̇ and
N f tanh(φ̇/ε) (ε = 0.5 rad/s, 0.2 % of the peak stroke rate) and the spring −k φ; on the
rotation the stops: at a depth d = |ψ| − ψ_s > 0, −sign(ψ) k_s d − c_s min(d/d_0, 1) ψ̇
(d_0 = 0.01 rad: the damping grows from zero at contact, so the torque stays continuous).
The drive voltage of a wing in a wingbeat is Flappy's (Fei et al. 2019): V = V0 + V_a cos θ,
θ the stroke phase (K1) of :mod:`.kinematics` with its fraction σ.

What is left out: the added mass (it would enter the mass matrix), the body's acceleration and
angular acceleration (the body's velocity and rate enter the blade velocity, ``nu``, ``omega``:
the free-flight plant of :mod:`.motor`), and the reaction torque of the rotor on the body.
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ...errors import ConfigError
from ...linalg3 import add
from .aerodynamics import wing_aerodynamics
from .frames import wing_axes
from .inertia import wing_inertial_reaction
from .kinematics import stroke_phase
from .layout import (G_ADDED_MASS, G_COM_Y, G_HINGE, G_INERTIAL, G_MEMBRANE_CENTRE,
                     G_MEMBRANE_INERTIA, G_MEMBRANE_MASS, G_SPAR_CENTRE, G_SPAR_INERTIA,
                     G_SPAR_MASS, flapping_table, offsets, pack_geometry)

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


@njit(cache=True, error_model="numpy")
def hinge_inertia(g):
    """``(J_spar, J_ss, J_cc, J_nn, J_sc)`` of (D1), kg m², from the parts in the geometry."""
    m, a = g[G_SPAR_MASS], g[G_SPAR_CENTRE]
    n = g[G_SPAR_CENTRE + 2]
    j_spar = g[G_SPAR_INERTIA + 1] + m * (a * a + n * n)
    m = g[G_MEMBRANE_MASS]
    a, b, n = g[G_MEMBRANE_CENTRE], g[G_MEMBRANE_CENTRE + 1], g[G_MEMBRANE_CENTRE + 2]
    return (j_spar, g[G_MEMBRANE_INERTIA] + m * (b * b + n * n),
            g[G_MEMBRANE_INERTIA + 1] + m * (a * a + n * n),
            g[G_MEMBRANE_INERTIA + 2] + m * (a * a + b * b), -m * a * b)


@njit(cache=True, error_model="numpy")
def wing_accelerations(side, phi, dphi, psi, dpsi, voltage, nu, omega, g, act):
    """``(φ̈, ψ̈)`` of (D2) for one wing, and its aerodynamic force and torque about the
    centre of mass (the geometry ``g`` and actuator ``act`` arrays)."""
    hinge = (g[G_HINGE], side * g[G_HINGE + 1] + (side - 1.0) * g[G_COM_Y], g[G_HINGE + 2])
    axes = wing_axes(side, phi, psi)
    force, torque = wing_aerodynamics(side, (phi, dphi, 0.0, psi, dpsi, 0.0), axes, hinge, nu,
                                      omega, g)
    # torque about the hinge: minus the moment of the force about the centre of mass
    tx = torque[0] - (hinge[1] * force[2] - hinge[2] * force[1])
    ty = torque[1] - (hinge[2] * force[0] - hinge[0] * force[2])
    tz = torque[2] - (hinge[0] * force[1] - hinge[1] * force[0])
    span = axes[0]
    gear, kt = act[A_GEAR], act[A_KT]
    current = (voltage - gear * kt * dphi) / act[A_R]
    q_phi = (-side * tz + gear * act[A_EFF] * kt * current - gear * gear * act[A_DAMPING] * dphi
             - gear * act[A_FRICTION] * math.tanh(dphi / FRICTION_RATE) - act[A_SPRING] * phi)
    q_psi = side * (tx * span[0] + ty * span[1] + tz * span[2])
    depth = abs(psi) - act[A_STOP]                 # into the stop
    if depth > 0.0:
        q_psi -= math.copysign(act[A_STOP_K] * depth, psi) \
            + act[A_STOP_C] * min(depth / STOP_DEPTH, 1.0) * dpsi
    j_spar, j_ss, j_cc, j_nn, j_sc = hinge_inertia(g)
    s, c = math.sin(psi), math.cos(psi)
    j_phi = j_spar + j_cc * c * c + j_nn * s * s + gear * gear * act[A_ROTOR]
    dj_phi = 2.0 * (j_nn - j_cc) * s * c
    m12 = -j_sc * c
    r1 = q_phi - dj_phi * dphi * dpsi - j_sc * s * dpsi * dpsi
    r2 = q_psi + 0.5 * dj_phi * dphi * dphi
    det = j_phi * j_ss - m12 * m12
    return (r1 * j_ss - m12 * r2) / det, (j_phi * r2 - m12 * r1) / det, force, torque


@njit(cache=True, error_model="numpy")
def drive_voltage(t, drive, base):
    """V = V0 + V_a cos θ of the wing whose block of ``drive`` starts at ``base``."""
    theta, _ = stroke_phase(t - drive[D_START], drive[D_FREQUENCY], drive[base + 2])
    return drive[base + 1] + drive[base] * math.cos(theta)


@njit(cache=True, error_model="numpy")
def wings_rhs(t, x, drive, nu, omega, g, act, dx):
    """dx/dt of the wings' state ``x`` (8,) = (φ, φ̇, ψ, ψ̇) left then right; writes ``dx``."""
    for w in range(2):
        side, base, i = 2.0 * w - 1.0, D_LEFT + 3 * w, 4 * w
        ddphi, ddpsi, _, _ = wing_accelerations(side, x[i], x[i + 1], x[i + 2], x[i + 3],
                                                drive_voltage(t, drive, base), nu, omega, g,
                                                act)
        dx[i], dx[i + 1], dx[i + 2], dx[i + 3] = x[i + 1], ddphi, x[i + 3], ddpsi
    return dx


def energy(x, g, act):
    """Kinetic energy (D1) plus the stroke spring's, J, of the wings' state ``x`` (8,)."""
    j_spar, j_ss, j_cc, j_nn, j_sc = hinge_inertia(g)
    total = 0.0
    for i in (0, 4):
        phi, dphi, psi, dpsi = x[i:i + 4]
        j_phi = (j_spar + j_cc * np.cos(psi) ** 2 + j_nn * np.sin(psi) ** 2
                 + act[A_GEAR] ** 2 * act[A_ROTOR])
        total += (0.5 * j_phi * dphi ** 2 - j_sc * np.cos(psi) * dphi * dpsi
                  + 0.5 * j_ss * dpsi ** 2 + 0.5 * act[A_SPRING] * phi ** 2)
    return total


@njit(cache=True, error_model="numpy")
def wings_motion(t, x, drive, nu, omega, g, act, dx, out):
    """dx/dt of the wings' state ``x`` (8,) into ``dx`` (as :func:`wings_rhs`) and their
    wrench (6,) on the body into ``out`` (as :func:`wings_wrench`), from one evaluation of
    (D2) per wing: what a free-flying plant needs at each instant. Returns ``out``."""
    from_inertia = g[G_INERTIAL] != 0.0
    for k in range(6):
        out[k] = 0.0
    for w in range(2):
        side, base, i = 2.0 * w - 1.0, D_LEFT + 3 * w, 4 * w
        phi, dphi, psi, dpsi = x[i], x[i + 1], x[i + 2], x[i + 3]
        ddphi, ddpsi, force, torque = wing_accelerations(
            side, phi, dphi, psi, dpsi, drive_voltage(t, drive, base), nu, omega, g, act)
        dx[i], dx[i + 1], dx[i + 2], dx[i + 3] = dphi, ddphi, dpsi, ddpsi
        if from_inertia:
            hinge = (g[G_HINGE], side * g[G_HINGE + 1] + (side - 1.0) * g[G_COM_Y],
                     g[G_HINGE + 2])
            f, m = wing_inertial_reaction(side, (phi, dphi, ddphi, psi, dpsi, ddpsi),
                                          wing_axes(side, phi, psi), hinge, g)
            force, torque = add(force, f), add(torque, m)
        for k in range(3):
            out[k] += force[k]
            out[3 + k] += torque[k]
    return out


@njit(cache=True, error_model="numpy")
def wings_wrench(t, x, drive, nu, omega, g, act, out):
    """The wrench (6,) of the dynamically driven wings on the body (aerodynamic and inertial,
    :mod:`.inertia`), body frame, about the centre of mass; writes ``out``."""
    return wings_motion(t, x, drive, nu, omega, g, act, np.empty(8), out)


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
    zero = np.zeros(3)
    k, y = np.empty((4, 8)), np.empty(8)
    nodes = (0.0, 0.5, 0.5, 1.0)
    for n in range(steps):     # one call site of wings_rhs: a quarter of the code to compile
        t = t0 + n * step
        if n >= steps - record:
            for i in range(8):
                states[n - (steps - record), i] = x[i]
        for i in range(8):
            y[i] = x[i]
        for stage in range(4):
            wings_rhs(t + nodes[stage] * step, y, drive, zero, zero, g, act, k[stage])
            if stage < 3:
                for i in range(8):
                    y[i] = x[i] + nodes[stage + 1] * step * k[stage, i]
        for i in range(8):
            x[i] += step / 6.0 * (k[0, i] + 2.0 * (k[1, i] + k[2, i]) + k[3, i])
    return x


@njit(cache=True, error_model="numpy")
def dynamic_wrench_series(t0, step, states, drive, g, act, out):
    """:func:`wings_wrench` at ``t0 + i step`` of each state (row i of ``states``), into the
    rows of ``out``."""
    zero, rate = np.zeros(3), np.empty(8)
    for i in range(states.shape[0]):
        wings_motion(t0 + i * step, states[i], drive, zero, zero, g, act, rate, out[i])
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
