"""Hover and the control allocation in volts, identified from the dynamic kinematics' own
tethered means (docs/flapping-model.md, "Dynamic kinematics in free flight").

The motor-driven wings (:mod:`.dynamics`) take four drive commands v = (V_a, ΔV, V0, s) —
the voltage amplitude, its differential (left − right), the voltage bias and the split cycle
of the voltage — which move four components of the wingbeat-mean wrench, y = (T, Mx, My, Mz)
with the thrust T = −Fz (up). At hover V_a = V_h supports the weight, T(V_h, 0, 0, 0) = m g,
and near it y ≈ y_h + B (v − v_h), B = ∂y/∂v by central differences.

Each mean is that of :func:`~.dynamics.tethered_dynamic` (the body fixed, classical
Runge–Kutta, 4000 steps a wingbeat) once the wings' motion is periodic: warm-started from the
periodic motion at the last voltage found, it is run wingbeat by wingbeat until the state at
the start of a wingbeat repeats to :data:`PERIODIC` (angles in rad, rates over 2πf), then one
wingbeat more for the mean. Nothing here is a stored number: every value comes from the
vehicle's table (and is kept in fwmav's cache, keyed by that table: :func:`fwmav.cache.stored`).
"""
from dataclasses import dataclass

import numpy as np

from ...cache import stored
from ...errors import ConfigError
from .allocation import OUTPUT_UNITS, OUTPUTS, _selected
from .dynamics import (integrate, pack_actuator, pack_drive, tethered_dynamic)
from .layout import G_ADDED_MASS, flapping_table, pack_geometry

INPUTS = ("voltage", "differential", "bias", "split_cycle")
INPUT_UNITS = ("V", "V", "V", "1")
#: Central-difference steps of the four drive commands.
STEPS = (0.1, 0.1, 0.1, 0.01)
STEPS_PER_WINGBEAT = 4000
#: The state at the start of a wingbeat repeats to this (rad; rates over 2πf): periodic.
PERIODIC = 1e-10
MAX_WINGBEATS = 200           # per mean, before the motion is declared not periodic
FROM_REST = 20                # wingbeats from rest before the first periodicity check
#: Flappy's identified sensitivities (Fei et al. 2019): lift N/V, roll N m/V (differential),
#: pitch N m/V (bias), yaw N m per unit split cycle.
FLAPPY = (0.0165, 0.9068e-3, 0.3199e-3, 1.8401e-3)
#: fwmav's sensitivity per command times these is per Flappy's command: Flappy's roll
#: command δ goes +δ on the left wing and −δ on the right, fwmav's differential ΔV = 2δ.
FLAPPY_SCALE = (1.0, 2.0, 1.0, 1.0)


@dataclass(frozen=True)
class VoltageAllocation:
    """Hover and the sensitivities of the mean wrench to the drive commands.

    Attributes
    ----------
    hover_voltage : float
        V_h, V, the voltage amplitude whose mean thrust equals the weight.
    hover_wrench : ndarray (6,)
        The mean wrench at hover, N and N m.
    hover_state : ndarray (8,)
        The wings' periodic state (φ, φ̇, ψ, ψ̇ left then right) at the start of a hover
        wingbeat (the drive's phase θ = 0).
    hover_body : ndarray (samples, 12)
        The body's periodic motion that the hover wingbeat's wrench drives, about its mean,
        at the wingbeat's instants (:func:`body_oscillation`); row 0 at its start.
    sensitivity : ndarray (4, 4)
        B[i, j] = ∂ OUTPUTS[i] / ∂ INPUTS[j] at hover (N or N m per V, per unit split cycle).
    full : ndarray (6, 4)
        ∂ (Fx, Fy, Fz, Mx, My, Mz) / ∂ INPUTS, the couplings included.
    frequency : float
        Hz.
    wingbeats : int
        Wingbeats run to find all this (the cost of the identification).
    """
    hover_voltage: float
    hover_wrench: np.ndarray
    hover_state: np.ndarray
    hover_body: np.ndarray
    sensitivity: np.ndarray
    full: np.ndarray
    frequency: float
    wingbeats: int

    def table(self):
        """The sensitivities as text, one row per output, and the diagonal in Flappy's
        commands (:data:`FLAPPY_SCALE`) beside Flappy's."""
        head = "".join(f"{f'd/d {n} ({u})':>24}" for n, u in zip(INPUTS, INPUT_UNITS))
        rows = [f"{'':14}{head}{'as Flappy':>12}{'Flappy':>12}"]
        for i, (name, unit, row) in enumerate(zip(OUTPUTS, OUTPUT_UNITS, self.sensitivity)):
            rows.append(f"{name + ' (' + unit + ')':14}" + "".join(f"{v:24.4e}" for v in row)
                        + f"{row[i] * FLAPPY_SCALE[i]:12.4e}{FLAPPY[i]:12.4e}")
        return "\n".join(rows)


class _Periodic:
    """The periodic tethered motion of a vehicle's dynamic wings, warm-started from the last
    one found; counts the wingbeats it runs."""

    def __init__(self, vehicle, frequency):
        self.vehicle, self.f = vehicle, frequency
        self.act = pack_actuator(vehicle)
        self.g = pack_geometry(flapping_table(vehicle))
        self.g[G_ADDED_MASS] = 0.0                 # as tethered_dynamic: (D2) has none
        self.x = None
        self.wingbeats = 0

    def settle(self, voltage, **commands):
        """The state at the start of a wingbeat of the periodic motion at these commands."""
        drive = pack_drive(0.0, self.f, voltage, **commands)
        step = 1.0 / (self.f * STEPS_PER_WINGBEAT)
        x = np.zeros(8) if self.x is None else self.x.copy()
        if self.x is None:
            integrate(x, drive, self.g, self.act, 0.0, step, FROM_REST * STEPS_PER_WINGBEAT,
                      0, np.empty((0, 8)))
            self.wingbeats += FROM_REST
        scale = np.tile([1.0, 2 * np.pi * self.f], 4)
        for _ in range(MAX_WINGBEATS):
            before = x.copy()
            integrate(x, drive, self.g, self.act, 0.0, step, STEPS_PER_WINGBEAT, 0,
                      np.empty((0, 8)))
            self.wingbeats += 1
            if np.abs((x - before) / scale).max() < PERIODIC:
                return x
        raise ConfigError(f"vehicle {self.vehicle.name}: the wings driven at {voltage:.4g} V "
                          f"({commands or 'symmetric'}) do not settle to a periodic motion "
                          f"in {MAX_WINGBEATS} wingbeats")

    def wingbeat(self, voltage, keep=False, **commands):
        """A periodic wingbeat at these commands (:class:`~.dynamics.DynamicResult`), and
        its start state; ``keep``: warm-start the next ones from it."""
        x = self.settle(voltage, **commands)
        result = tethered_dynamic(self.vehicle, voltage, frequency=self.f, cycles=1,
                                  steps=STEPS_PER_WINGBEAT, start=x, **commands)
        self.wingbeats += 1
        if keep:
            self.x = x
        return result, x

    def mean(self, voltage, **commands):
        """The mean wrench (6,) of a periodic wingbeat at these commands."""
        return self.wingbeat(voltage, **commands)[0].mean


def identify_motor(vehicle, voltage_limit, frequency=None):
    """Hover voltage and allocation in volts of ``vehicle`` (with
    ``[vehicle.flapping.actuator]``), the hover voltage sought below ``voltage_limit`` (V);
    a :class:`VoltageAllocation`. Cached within a process per vehicle, limit and frequency
    (a vehicle is immutable), and across processes in fwmav's cache
    (:func:`fwmav.cache.stored`, keyed by the vehicle's data)."""
    table = flapping_table(vehicle)
    pack_actuator(vehicle)                             # ConfigError without an actuator
    f = table.wingbeat_frequency if frequency is None else float(frequency)
    if not 0 < voltage_limit < np.inf:
        raise ConfigError(f"voltage limit {voltage_limit!r}: must be positive and finite")
    key = (vehicle.name, vehicle.mass, vehicle.gravity, np.asarray(vehicle.inertia).tobytes(),
           table.model_dump_json(), f, float(voltage_limit))
    if key not in _FOUND:
        _FOUND[key] = stored(VoltageAllocation, repr(key),
                             lambda: _identify(vehicle, f, float(voltage_limit)))
    return _FOUND[key]


_FOUND = {}


def _identify(vehicle, f, voltage_limit):
    weight = vehicle.mass * vehicle.gravity
    if not weight > 0:
        from .allocation import no_weight
        raise ConfigError(no_weight(vehicle))
    wings = _Periodic(vehicle, f)
    hover = _hover_voltage(wings, weight, voltage_limit)
    result, state = wings.wingbeat(hover, keep=True)
    reach = float(np.abs(result.state[:, [0, 4]]).max())
    limit = flapping_table(vehicle).stroke_limit
    if reach > limit:           # the motor has no stop: it would drive the wings past it
        raise ConfigError(f"vehicle {vehicle.name}: the motor holds the weight {weight:.4g} N "
                          f"only with a stroke of ±{np.degrees(reach):.0f} deg, beyond the "
                          f"stroke limit ±{np.degrees(limit):.1f} deg: the wings are too "
                          f"small for it")
    full = np.empty((6, 4))
    for j, h in enumerate(STEPS):
        sides = []
        for sign in (1.0, -1.0):
            commands = {INPUTS[j]: sign * h} if j else {}
            sides.append(wings.mean(hover + sign * h if j == 0 else hover, **commands))
        full[:, j] = (sides[0] - sides[1]) / (2 * h)
    body = body_oscillation(result.wrench, f, vehicle.mass, vehicle.inertia)
    return VoltageAllocation(hover, result.mean, state, body, _selected(full.T).T, full, f,
                             wings.wingbeats)


def _hover_voltage(wings, weight, voltage_limit, tol=1e-12):
    """V_a whose periodic mean thrust is the weight: secant steps on log T against log V_a
    (the thrust grows about as V_a^1.6), each warm-started from the last, from the voltage
    limit (where the wings settle firmly on their stops; a vehicle they cannot lift there is
    refused with the lift they reach)."""
    v = voltage_limit
    points = []
    for _ in range(30):
        thrust = -wings.wingbeat(v, keep=True)[0].mean[2]
        if thrust <= 0:
            raise ConfigError(f"vehicle {wings.vehicle.name}: no thrust at {v:.4g} V"
                              + (" (the air density is 0)"
                                 if wings.vehicle.flapping.air_density == 0 else ""))
        if not points and thrust < weight:
            raise ConfigError(f"vehicle {wings.vehicle.name}: the wings cannot support the "
                              f"weight {weight:.4g} N within the voltage limit "
                              f"{voltage_limit:g} V: they lift {thrust:.4g} N there")
        points.append((np.log(v), np.log(thrust)))
        if abs(thrust - weight) <= tol * weight:
            return v
        slope = 2.0
        if len(points) > 1 and points[-1][0] != points[-2][0]:
            slope = (points[-1][1] - points[-2][1]) / (points[-1][0] - points[-2][0])
            slope = min(max(slope, 0.5), 4.0)
        v = float(np.exp(points[-1][0] + (np.log(weight) - points[-1][1]) / slope))
        if v > voltage_limit:
            raise ConfigError(f"vehicle {wings.vehicle.name}: the wings cannot support the "
                              f"weight {weight:.4g} N within the voltage limit "
                              f"{voltage_limit:g} V (needs about {v:.4g} V)")
    raise ConfigError(f"vehicle {wings.vehicle.name}: no hover voltage found in 30 steps "
                      f"(last {v:.4g} V)")



def _periodic_integral(samples, frequency):
    """The zero-mean periodic antiderivative of equally spaced samples of one period (rows),
    column by column, spectrally (the samples' own mean removed first)."""
    n = samples.shape[0]
    spectrum = np.fft.rfft(samples, axis=0)
    k = np.arange(spectrum.shape[0])[:, None]
    spectrum[0] = 0.0
    spectrum[1:] /= 2j * np.pi * frequency * k[1:]
    return np.fft.irfft(spectrum, n, axis=0)


def body_oscillation(wrench, frequency, mass, inertia):
    """The body's periodic motion about its mean under a periodic wrench, to first order.

    ``wrench`` (samples, 6) at equal steps over one wingbeat (body frame); the body, level,
    moves too little for its motion to change the wrench or its axes: angular momentum
    I ω = ∫ (M − M̄) dt and momentum m v = ∫ (F − F̄) dt, each about its mean, their
    integrals the angles and the position. Returns (samples, 12): angles (≈ the Euler angles'
    departure), their rates, position and velocity, the body's layout.
    """
    momentum = _periodic_integral(wrench[:, 3:6], frequency)
    rate = np.linalg.solve(inertia, momentum.T).T
    velocity = _periodic_integral(wrench[:, 0:3], frequency) / mass
    return np.hstack([_periodic_integral(rate, frequency), rate,
                      _periodic_integral(velocity, frequency), velocity])
