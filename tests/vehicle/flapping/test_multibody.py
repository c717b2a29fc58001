"""The vehicle as one multibody system (fwmav.vehicle.flapping.multibody): what must hold
whatever the parameters — momentum in vacuum, a still body under massless wings, the
totals at rest — and the reaction on a held torso against the independent NumPy reference."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fwmav.errors import ConfigError
from fwmav.vehicle.flapping import multibody, reference
from fwmav.vehicle.flapping.layout import (C_LEFT, C_RIGHT, G_MEMBRANE_MASS, G_RHO,
                                           G_SPAR_INERTIA, G_SPAR_MASS,
                                           G_MEMBRANE_INERTIA, cycle_from_commands, pack_geometry)
from fwmav.vehicle.flapping.wrench import body_wrench, cycle_angles
from fwmav.vehicle.model import load_vehicle

from flapping_cases import TABLE, VEHICLE

F = TABLE.wingbeat_frequency
SPLIT = 0.05
CYCLE = cycle_from_commands(0.0, F, 2.2, 0.785, 3.0, differential=0.1, bias=0.05,
                            split_cycle=SPLIT)


def joints(t, cycle=CYCLE):
    left, right = cycle_angles(t, cycle, C_LEFT), cycle_angles(t, cycle, C_RIGHT)
    wings = np.array([left[0], left[1], left[3], left[4], right[0], right[1], right[3],
                      right[4]])
    return wings, np.array([left[2], left[5], right[2], right[5]])


def skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def free_flight(g, wingbeats):
    """The torso in vacuum under the prescribed wings, from rest: (R, ω, position, velocity)
    at each wingbeat's end, integrated tightly between the kinks of the kinematics."""
    m_sys, h = np.empty((10, 10)), np.empty(10)

    def rhs(t, y):
        r, w = y[:9].reshape(3, 3), y[9:12]
        wings, accel = joints(t)
        angular, relative, _ = multibody.prescribed_motion(w, wings, accel, np.zeros(6), g,
                                                           m_sys, h)
        return np.concatenate([(r @ skew(w)).ravel(), angular, y[15:18], r @ relative])

    period = 1.0 / F
    y = np.concatenate([np.eye(3).ravel(), np.zeros(9)])
    out = [y]
    for k in range(wingbeats):
        for a, b in ((0.0, 0.5 - SPLIT), (0.5 - SPLIT, 0.5 + SPLIT), (0.5 + SPLIT, 1.0)):
            y = solve_ivp(rhs, ((k + a) * period, (k + b) * period), y, method="DOP853",
                          rtol=1e-12, atol=1e-14).y[:, -1]
        out.append(y)
    return out


def system_momentum(y, t, g):
    """Linear momentum, angular momentum about the centre of mass and the centre of mass,
    inertial frame."""
    r, w = y[:9].reshape(3, 3), y[9:12]
    wings, _ = joints(t)
    h_o, p, first = multibody.system_momentum(w, r.T @ y[15:18], wings, g)
    mass = VEHICLE.mass
    return r @ p, r @ h_o - np.cross(r @ first, r @ p) / mass, y[12:15] + r @ first / mass


def test_in_vacuum_the_system_keeps_its_momentum_and_its_centre_of_mass_moves_uniformly():
    g = pack_geometry(VEHICLE)
    states = free_flight(g, 4)
    p0, h0, c0 = system_momentum(states[0], 0.0, g)
    assert np.abs(p0).max() > 1e-5                    # the wings start with momentum
    for k, y in enumerate(states[1:], start=1):
        p, h, c = system_momentum(y, k / F, g)
        assert np.abs(p - p0).max() < 1e-9 * np.abs(p0).max()
        assert np.abs(h - h0).max() < 1e-9 * np.abs(h0).max()
        np.testing.assert_allclose(c, c0 + p0 / VEHICLE.mass * k / F, rtol=0, atol=1e-12)
    # while the torso itself swings and moves: the test is not of a body at rest
    assert np.abs(states[-1][12:15]).max() > 1e-4


def test_massless_wings_leave_the_body_still():
    g = pack_geometry(VEHICLE)
    g[G_SPAR_MASS] = g[G_MEMBRANE_MASS] = 0.0
    g[G_SPAR_INERTIA:G_SPAR_INERTIA + 9] = g[G_MEMBRANE_INERTIA:G_MEMBRANE_INERTIA + 9] = 0.0
    m_sys, h = np.empty((10, 10)), np.empty(10)
    for t in np.linspace(0.0, 1.0 / F, 17):
        wings, accel = joints(t)
        angular, relative, _ = multibody.prescribed_motion(np.zeros(3), wings, accel,
                                                           np.zeros(6), g, m_sys, h)
        assert np.abs(angular).max() == 0.0 and np.abs(relative).max() == 0.0


def test_the_torso_rows_at_rest_are_the_vehicle_totals():
    g = pack_geometry(VEHICLE)
    m_sys, h = np.empty((10, 10)), np.empty(10)
    first = multibody.assemble(np.zeros(3), np.zeros(8), g, m_sys, h)
    inertia = VEHICLE.inertia
    np.testing.assert_allclose(m_sys[:3, :3], inertia, rtol=0, atol=1e-4 * inertia.max())
    np.testing.assert_allclose(m_sys[3:6, 3:6], VEHICLE.mass * np.eye(3), rtol=1e-12)
    assert np.abs(first).max() < 1e-7 * VEHICLE.mass   # O is the centre of mass (to its digits)
    np.testing.assert_allclose(m_sys, m_sys.T, rtol=0, atol=1e-20)


@pytest.mark.parametrize("t", np.array([0.05, 0.3, 0.45, 0.62, 0.9]) / F)
def test_the_reaction_on_a_held_torso_is_that_of_the_independent_reference(t):
    vacuum = TABLE.model_copy(update={"air_density": 0.0})
    g = pack_geometry(vacuum)
    assert g[G_RHO] == 0.0
    zero = np.zeros(3)
    compiled = body_wrench(t, CYCLE, zero, zero, g, np.zeros(6))
    numpy = reference.reference_wrench(t, CYCLE, zero, zero, vacuum,
                                       lambda r: np.full_like(r, TABLE.wing.mean_chord))[0]
    np.testing.assert_allclose(compiled, numpy, rtol=0, atol=1e-9 * np.abs(numpy).max())


def test_a_part_whose_inertia_no_rigid_body_has_is_refused(tmp_path):
    text = (VEHICLE_FILE.read_text()
            .replace("[0.0, 0.0001e-9, 21.4402e-9]", "[0.0, 0.0001e-9, 50.0e-9]"))
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="no rigid body has"):
        load_vehicle(path)


def test_an_inertia_that_is_not_the_parts_total_is_refused_with_the_total(tmp_path):
    text = VEHICLE_FILE.read_text().replace("[5552.5849,", "[4238.1285,")
    path = tmp_path / "torso-only.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"5\.5526e\+03"):
        load_vehicle(path)


from importlib.resources import files  # noqa: E402

VEHICLE_FILE = files("fwmav.vehicle") / "data" / "flapping-hummingbird.toml"


def test_the_body_s_accelerations_are_those_of_newton_and_euler_for_each_part():
    # the independent NumPy reference: each part's motion from rotation matrices and their
    # derivatives, Newton and Euler summed over torso and parts, gravity on every part
    vacuum = TABLE.model_copy(update={"air_density": 0.0})
    g = pack_geometry(vacuum)
    rng = np.random.default_rng(7)
    m_sys, h = np.empty((10, 10)), np.empty(10)
    chord = lambda r: np.full_like(r, TABLE.wing.mean_chord)      # noqa: E731
    for t in rng.uniform(0.0, 1.0 / F, 6):
        omega, nu, gravity = rng.normal(0, 20.0, 3), rng.normal(0, 1.0, 3), rng.normal(0, 9.81, 3)
        wings, accel = joints(t)
        angular, relative, _ = multibody.prescribed_motion(omega, wings, accel, np.zeros(6),
                                                           g, m_sys, h)
        ref_angular, ref_linear = reference.free_body_motion(t, CYCLE, nu, omega, gravity,
                                                             vacuum, chord)
        np.testing.assert_allclose(angular, ref_angular[0], rtol=0,
                                   atol=1e-9 * np.abs(ref_angular).max())
        # (M2) is solved without gravity: its acceleration is the reference's less g
        np.testing.assert_allclose(np.add(relative, gravity), ref_linear[0], rtol=0,
                                   atol=1e-9 * np.abs(ref_linear).max())
