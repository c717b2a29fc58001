"""Hover and the control allocation, identified from the model's own tethered means.

The averaged model of a flapping-wing vehicle takes the wingbeat-mean wrench as its input
(docs/flapping-model.md, "Allocation"). Four kinematic commands u = (Φ, ΔΦ, φ0, s) —
amplitude, differential amplitude (left − right), bias and split cycle — move four of its
components y = (T, Mx, My, Mz), with the thrust T = −Fz (up). At hover, Φ = Φ_h supports the
weight, T(Φ_h, 0, 0, 0) = m g, and near it y ≈ y_h + B (u − u_h); B = ∂y/∂u is taken by central
differences of :func:`~.tethered.mean_wrench`. Nothing here is a stored number: every value
comes from the vehicle's table (and is kept in fwmav's cache, keyed by that table, so that a
later process reads it: :func:`fwmav.cache.stored`).
"""
from dataclasses import dataclass

import numpy as np
from ...cache import stored
from ...errors import ConfigError
from .layout import cycle_from_commands, flapping_table, pack_geometry
from .tethered import mean_wrench

INPUTS = ("amplitude", "differential", "bias", "split_cycle")
INPUT_UNITS = ("rad", "rad", "rad", "1")
OUTPUTS = ("thrust", "roll", "pitch", "yaw")
OUTPUT_UNITS = ("N", "N m", "N m", "N m")
STEPS = (1e-3, 1e-3, 1e-3, 1e-3)


@dataclass(frozen=True)
class Allocation:
    """Hover and the sensitivities of the mean wrench to the kinematic commands.

    Attributes
    ----------
    hover_amplitude : float
        Φ_h, rad peak to peak, whose mean thrust equals the weight.
    hover_wrench : ndarray, shape (6,)
        The mean wrench at hover, N and N m.
    sensitivity : ndarray, shape (4, 4)
        B[i, j] = ∂ OUTPUTS[i] / ∂ INPUTS[j] at hover (N or N m per rad, per unit split cycle).
    full : ndarray, shape (6, 4)
        ∂ (Fx, Fy, Fz, Mx, My, Mz) / ∂ INPUTS, the couplings included.
    pitch_amplitude, sharpness, phase, frequency : float
        The rotation and frequency the wings flapped with.
    """
    hover_amplitude: float
    hover_wrench: np.ndarray
    sensitivity: np.ndarray
    full: np.ndarray
    pitch_amplitude: float
    sharpness: float
    phase: float
    frequency: float

    def table(self):
        """The sensitivities as text, one row per output."""
        head = "".join(f"{f'd/d {n} ({u})':>26}" for n, u in zip(INPUTS, INPUT_UNITS))
        rows = [f"{'':14}{head}"]
        for name, unit, row in zip(OUTPUTS, OUTPUT_UNITS, self.sensitivity):
            rows.append(f"{name + ' (' + unit + ')':14}" + "".join(f"{v:26.4e}" for v in row))
        return "\n".join(rows)


def _selected(wrench):
    """(T, Mx, My, Mz) of a wrench (…, 6)."""
    return np.stack([-wrench[..., 2], wrench[..., 3], wrench[..., 4], wrench[..., 5]], -1)


def identify(vehicle, pitch_amplitude=None, sharpness=None, phase=None, frequency=None):
    """Hover amplitude and allocation of ``vehicle`` (a :class:`~fwmav.vehicle.model.Vehicle`
    with a ``[vehicle.flapping]`` table); the rotation defaults to the table's
    ``[vehicle.flapping.kinematics]``."""
    table = flapping_table(vehicle)
    nominal = table.kinematics
    psi_m = nominal.pitch_amplitude if pitch_amplitude is None else pitch_amplitude
    c = nominal.rotation_sharpness if sharpness is None else sharpness
    delta = nominal.rotation_phase if phase is None else phase
    f = table.wingbeat_frequency if frequency is None else frequency
    key = repr((vehicle.name, vehicle.mass, vehicle.gravity, table.model_dump_json(),
                float(psi_m), float(c), float(delta), float(f)))
    return stored(Allocation, key, lambda: _identify(vehicle, table, psi_m, c, delta, f))


def _identify(vehicle, table, psi_m, c, delta, f):
    from scipy.optimize import brentq       # 0.2 s of import, only when not yet stored
    geometry = pack_geometry(table)
    weight = vehicle.mass * vehicle.gravity

    def wrench(amplitude, differential=0.0, bias=0.0, split_cycle=0.0):
        cycle = cycle_from_commands(0.0, f, amplitude, psi_m, c, differential=differential,
                                    bias=bias, split_cycle=split_cycle, phase=delta)
        return mean_wrench(cycle, geometry)

    top = 2.0 * table.stroke_limit
    if not weight > 0:
        raise ConfigError(no_weight(vehicle))
    reach = -wrench(top)[2]
    if reach < weight:
        raise ConfigError(f"vehicle {vehicle.name}: the wings cannot support the weight "
                          f"{weight:.4g} N within the stroke limits: they lift {reach + 0.0:.4g} N at "
                          f"the widest stroke, {np.degrees(top):.1f} deg"
                          + (" (the air density is 0)" if table.air_density == 0 else ""))
    hover = brentq(lambda a: -wrench(a)[2] - weight, 1e-3, top, xtol=1e-12, rtol=1e-14)
    u0 = np.array([hover, 0.0, 0.0, 0.0])
    full = np.empty((6, 4))
    for j, h in enumerate(STEPS):
        du = np.zeros(4)
        du[j] = h
        full[:, j] = (wrench(*(u0 + du)) - wrench(*(u0 - du))) / (2 * h)
    return Allocation(hover, wrench(hover), _selected(full.T).T, full, psi_m, c, delta, f)


def no_weight(vehicle):
    """Why a vehicle without weight has no hover to allocate about."""
    return (f"vehicle {vehicle.name}: gravity is {vehicle.gravity:g}, so there is no hover to "
            f"identify an allocation about; without gravity fly the wings' own commands "
            f"([plant] commands = \"kinematics\", e.g. flapping-vacuum)")
