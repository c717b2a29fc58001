"""The two flat arrays the body wrench reads: the vehicle's geometry and one wingbeat's
kinematic parameters.

Both layouts are declared once, as (name, size, meaning); the offsets are computed from the
declaration and kept as module constants, which numba compiles in. :func:`pack_geometry`
fills the geometry from a vehicle's ``[vehicle.flapping]`` table, :func:`pack_cycle` and
:func:`cycle_from_commands` fill the parameters of a wingbeat.

Wings are indexed 0 (left, side sign s = −1) and 1 (right, s = +1).
"""
import numpy as np

from ...errors import ConfigError
from ...layouts import offsets

#: The geometry, in SI units, body frame (x forward, y right, z down); lengths from the
#: centre of mass. Switches are 0.0 or 1.0.
GEOMETRY = (
    ("AIR_DENSITY", 1, "ρ, kg/m^3"),
    ("LENGTH", 1, "R, m"),
    ("CHORD", 1, "c̄, m"),
    ("RADIUS_MOMENTS", 4, "r̂00, r̂11, r̂22, r̂33"),
    ("CHORD_MOMENTS", 3, "ẑ0, ẑ1, ẑ2 (chord squared)"),
    ("CUBE_MOMENTS", 2, "ĉ0, ĉ1 (chord cubed)"),
    ("DAMPING_MOMENT", 1, "ẑ_rd (chord to the fourth)"),
    ("DAMPING_COEFFICIENT", 1, "C_rd of the rotational damping"),
    ("HINGE", 3, "right hinge from the centre of mass, m (left: y negated)"),
    ("COM_Y", 1, "y of the centre of mass from the body origin, m (mirrors the left hinge)"),
    ("COEFFICIENTS", 1, "0: Flappy's C_N, 1: Dickinson, Lehmann & Sane (1999)"),
    ("ROTATIONAL", 1, "1: add the rotational force (Sane & Dickinson 2002)"),
    ("ROTATIONAL_COEFFICIENT", 1, "C_rot"),
    ("ADDED_MASS", 1, "1: add the added-mass force"),
    ("INERTIAL", 1, "1: the wings' parts move as bodies of their own; 0: their mass is "
                    "fixed in the torso at rest (the parts' masses below are then 0)"),
    ("TORSO_MASS", 1, "kg"),
    ("TORSO_CENTRE", 3, "m, from the centre of mass O"),
    ("TORSO_INERTIA", 9, "kg m^2 about its centre, body axes, row by row"),
    ("SPAR_MASS", 1, "kg, leading edge"),
    ("SPAR_CENTRE", 3, "m, [span, chord, normal] from the hinge"),
    ("SPAR_INERTIA", 9, "kg m^2 about its centre, [span, chord, normal] axes, row by row"),
    ("MEMBRANE_MASS", 1, "kg"),
    ("MEMBRANE_CENTRE", 3, "m, [span, chord, normal] from the hinge"),
    ("MEMBRANE_INERTIA", 9, "kg m^2 about its centre, [span, chord, normal] axes, row by row"),
)

#: One wing's parameters for one wingbeat (piecewise constant: they change at reversal).
WING = (
    ("AMPLITUDE", 1, "Φ, rad peak to peak"),
    ("BIAS", 1, "φ0, rad (> 0: the mean stroke forward of the hinge)"),
    ("FRACTION", 1, "σ, the fraction of the wingbeat spent going from front to back"),
    ("PITCH_AMPLITUDE", 1, "ψm, rad"),
    ("SHARPNESS", 1, "C of the rotation"),
    ("PHASE", 1, "δ, rad (> 0: the rotation leads)"),
)

#: One wingbeat: when it starts, its frequency, then WING for the left and the right wing.
CYCLE = (
    ("START", 1, "t at which the wingbeat starts (the wings at their front stroke reversal), s"),
    ("FREQUENCY", 1, "f, Hz"),
    ("LEFT", len(WING), "the left wing's WING"),
    ("RIGHT", len(WING), "the right wing's WING"),
)


GEOMETRY_OFFSET, GEOMETRY_SIZE = offsets(GEOMETRY)
WING_OFFSET, WING_SIZE = offsets(WING)
CYCLE_OFFSET, CYCLE_SIZE = offsets(CYCLE)
# module constants, compiled in by numba
(G_RHO, G_LENGTH, G_CHORD, G_RADIUS, G_ZCP, G_CUBE, G_ZRD, G_CRD, G_HINGE, G_COM_Y,
 G_COEFFICIENTS, G_ROTATIONAL, G_CROT, G_ADDED_MASS, G_INERTIAL, G_TORSO_MASS, G_TORSO_CENTRE,
 G_TORSO_INERTIA, G_SPAR_MASS, G_SPAR_CENTRE, G_SPAR_INERTIA, G_MEMBRANE_MASS,
 G_MEMBRANE_CENTRE, G_MEMBRANE_INERTIA) = GEOMETRY_OFFSET.values()
W_AMPLITUDE, W_BIAS, W_FRACTION, W_PITCH, W_SHARPNESS, W_PHASE = WING_OFFSET.values()
C_START, C_FREQUENCY, C_LEFT, C_RIGHT = CYCLE_OFFSET.values()


def flapping_table(vehicle):
    """The ``[vehicle.flapping]`` table of a :class:`~fwmav.vehicle.model.Vehicle`, or
    :class:`ConfigError` if it has none."""
    table = getattr(vehicle, "flapping", None)
    if table is None:
        raise ConfigError(f"vehicle {vehicle.name}: has no [vehicle.flapping] table, so it "
                          f"has no wings to flap (e.g. flapping-hummingbird has one)")
    return table


def pack_geometry(vehicle):
    """The geometry array (:data:`GEOMETRY`) of a vehicle with a ``[vehicle.flapping]``
    table (a :class:`~fwmav.vehicle.model.Vehicle`, or the table itself)."""
    from ...schema.flapping import Flapping
    table = vehicle if isinstance(vehicle, Flapping) else flapping_table(vehicle)
    from .parts import local_inertia, rest_totals
    w = table.wing
    com = np.asarray(table.centre_of_mass, dtype=float)
    torso, spar, membrane = table.torso, table.leading_edge, table.membrane
    torso_values = (torso.mass, np.asarray(torso.centre, dtype=float) - com,
                    local_inertia(torso.inertia))
    spar_mass, membrane_mass = spar.mass, membrane.mass
    if not table.wing_inertia:       # the whole vehicle one rigid body, as at rest
        mass, centre, inertia = rest_totals(table)
        torso_values, spar_mass, membrane_mass = (mass, centre - com, inertia), 0.0, 0.0
    values = {
        "AIR_DENSITY": table.air_density, "LENGTH": w.length, "CHORD": w.mean_chord,
        "RADIUS_MOMENTS": w.radius_moments, "CHORD_MOMENTS": w.chord_moments,
        "CUBE_MOMENTS": w.chord_cube_moments, "DAMPING_MOMENT": w.damping_moment,
        "DAMPING_COEFFICIENT": w.damping_coefficient,
        "HINGE": np.asarray(w.hinge, dtype=float) - com, "COM_Y": com[1],
        "COEFFICIENTS": {"flappy": 0.0, "dickinson-1999": 1.0}[table.coefficients],
        "ROTATIONAL": float(table.rotational_circulation),
        "ROTATIONAL_COEFFICIENT": table.rotational_coefficient,
        "ADDED_MASS": float(table.added_mass), "INERTIAL": float(table.wing_inertia),
        "TORSO_MASS": torso_values[0], "TORSO_CENTRE": torso_values[1],
        "TORSO_INERTIA": torso_values[2].ravel(),
        "SPAR_MASS": spar_mass, "SPAR_CENTRE": spar.centre,
        "SPAR_INERTIA": local_inertia(spar.inertia).ravel() * (spar_mass > 0),
        "MEMBRANE_MASS": membrane_mass, "MEMBRANE_CENTRE": membrane.centre,
        "MEMBRANE_INERTIA": local_inertia(membrane.inertia).ravel() * (membrane_mass > 0),
    }
    g = np.empty(GEOMETRY_SIZE)
    for name, size, _ in GEOMETRY:
        g[GEOMETRY_OFFSET[name]:GEOMETRY_OFFSET[name] + size] = values[name]
    return g


def pack_cycle(start, frequency, left, right):
    """The wingbeat array (:data:`CYCLE`); ``left`` and ``right`` map the names of
    :data:`WING` (lower case) to values."""
    c = np.empty(CYCLE_SIZE)
    c[C_START], c[C_FREQUENCY] = start, frequency
    for base, wing in ((C_LEFT, left), (C_RIGHT, right)):
        for name, _, _ in WING:
            c[base + WING_OFFSET[name]] = wing[name.lower()]
    return c


def cycle_from_commands(start, frequency, amplitude, pitch_amplitude, sharpness, *,
                        differential=0.0, bias=0.0, split_cycle=0.0, phase=0.0):
    """A wingbeat from the four control inputs (docs/flapping-model.md, "Sign conventions").

    Parameters
    ----------
    amplitude : float
        Φ, rad, mean peak-to-peak stroke of the two wings.
    differential : float
        rad, Φ_left − Φ_right (each wing ± half of it): > 0 rolls right (+Mx).
    bias : float
        φ0, rad, the same on both wings: > 0 (mean stroke forward) pitches up (+My).
    split_cycle : float
        s: the right wing spends σ = 0.5 + s of the wingbeat going from front to back, the
        left 0.5 − s.
    pitch_amplitude, sharpness, phase
        ψm (rad), C and δ (rad) of the rotation of both wings.
    """
    common = {"bias": bias, "pitch_amplitude": pitch_amplitude, "sharpness": sharpness,
              "phase": phase}
    left = {"amplitude": amplitude + 0.5 * differential, "fraction": 0.5 - split_cycle, **common}
    right = {"amplitude": amplitude - 0.5 * differential, "fraction": 0.5 + split_cycle,
             **common}
    return pack_cycle(start, frequency, left, right)
