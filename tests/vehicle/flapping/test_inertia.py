"""The reaction of the wings' motion on the body: Newton's law for the moving parts, and its
size against the aerodynamic wrench."""
import numpy as np
import pytest

from fwmav.vehicle.flapping import reference
from fwmav.vehicle.flapping.frames import wing_axes
from fwmav.vehicle.flapping.inertia import wing_inertial_reaction
from fwmav.vehicle.flapping.kinematics import wing_angles
from fwmav.vehicle.flapping.layout import G_INERTIAL, cycle_from_commands, pack_geometry
from fwmav.vehicle.flapping.wrench import body_wrench

from flapping_cases import TABLE, VEHICLE

F = TABLE.wingbeat_frequency
P = (2.2, 0.1, 0.56, 0.7, 3.0, 0.2)          # amplitude, bias, fraction, ψm, C, δ


def part_centres(tau, side):
    """Centres of the spar and the membrane from the hinge at ``tau``, by rotation matrices."""
    phi, _, _, psi, _, _ = reference.angles(np.atleast_1d(tau), F, *P)
    base = np.array([[0.0, side, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    rz, ry = reference._rz(-side * phi), reference._ry(psi)
    spar = rz @ (np.asarray(TABLE.leading_edge.centre) @ base)
    membrane = rz @ ry @ (np.asarray(TABLE.membrane.centre) @ base)
    return spar[0], membrane[0]


@pytest.mark.parametrize("side", [-1.0, 1.0])
def test_the_reaction_force_is_minus_mass_times_the_acceleration_of_the_parts(side):
    g = pack_geometry(VEHICLE)
    h = 1e-6 / F
    for tau in np.array([0.1, 0.3, 0.45, 0.7, 0.9]) / F:
        a = [(p + m - 2 * c) / h ** 2 for p, m, c in zip(part_centres(tau + h, side),
                                                          part_centres(tau - h, side),
                                                          part_centres(tau, side))]
        expected = -(TABLE.leading_edge.mass * a[0] + TABLE.membrane.mass * a[1])
        angles = wing_angles(tau, F, *P)
        force, _ = wing_inertial_reaction(side, angles, wing_axes(side, angles[0], angles[3]),
                                          (0.0, 0.0, 0.0), g)
        np.testing.assert_allclose(force, expected, rtol=0, atol=1e-4 * np.abs(expected).max())


def test_the_reaction_has_no_mean_but_dwarfs_the_aerodynamic_wrench_at_instants():
    on = pack_geometry(VEHICLE)
    off = on.copy()
    off[G_INERTIAL] = 0.0
    cycle = cycle_from_commands(0.0, F, np.radians(124), 0.785, 3.0)
    t = (np.arange(2000) + 0.5) / (2000 * F)
    zero = np.zeros(3)
    total = np.array([body_wrench(x, cycle, zero, zero, on, np.zeros(6)) for x in t])
    aero = np.array([body_wrench(x, cycle, zero, zero, off, np.zeros(6)) for x in t])
    inertial = total - aero
    assert np.abs(inertial.mean(0)).max() < 1e-9 * np.abs(inertial).max()
    # the spars' 0.7 g, both swinging fore and aft in phase: the force peaks near 8 weights
    assert np.abs(inertial[:, 0]).max() > 3 * np.abs(aero[:, 0]).max()
    assert np.abs(inertial[:, 0]).max() > 5 * VEHICLE.mass * VEHICLE.gravity
