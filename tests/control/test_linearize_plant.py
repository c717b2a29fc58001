"""The averaged rigid body linearised at rest: (3) with (1) and (61), checked against the
vehicle files."""
import tomllib
from pathlib import Path

import numpy as np
import pytest

import fwmav.control as fc
from fwmav.vehicle.attitude import inertia_matrix
from fwmav.vehicle.kinematics import rotation_inertial_from_body

DATA = Path(__file__).resolve().parents[2] / "src" / "fwmav" / "vehicle" / "data"
STATES = ("roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate",
          "x", "y", "z", "vx", "vy", "vz")
RATE, VELOCITY = slice(3, 6), slice(9, 12)
TORQUE, FORCE, D_TORQUE, D_FORCE = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


def vehicle_file(name):
    """Mass, gravity and inertia as the vehicle's TOML file gives them."""
    table = tomllib.loads((DATA / f"{name}.toml").read_text())["vehicle"]
    inertia = np.array(table["inertia"], float) * table.get("inertia_scale", 1.0)
    return table["mass"], table["gravity"], inertia


@pytest.mark.parametrize("name", ["unit", "hummingbird-robot"])
def test_hover_input_matrix_is_inverse_inertia_on_rates_and_rotation_over_mass_on_velocities(
        name):
    mass, gravity, inertia = vehicle_file(name)
    sys = fc.linearize_plant(name)
    assert tuple(sys.state_labels) == STATES == tuple(sys.output_labels)
    assert tuple(sys.input_labels) == tuple(
        f"{k}_{a}" for k in ("u", "d") for a in ("roll", "pitch", "yaw", "x", "y", "z"))
    b = sys.B
    expected = np.zeros((12, 12))
    expected[RATE, TORQUE] = expected[RATE, D_TORQUE] = np.linalg.inv(inertia)   # M_r = I_p
    expected[VELOCITY, FORCE] = rotation_inertial_from_body(np.zeros(3)) / mass  # R_IB = I
    expected[VELOCITY, D_FORCE] = np.eye(3) / mass          # inertial disturbance force
    np.testing.assert_allclose(b, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("name", ["unit", "hummingbird-robot"])
def test_hover_state_matrix_is_kinematics_and_the_tilt_of_the_hover_thrust(name):
    # (4), (62): the angles and positions integrate the rates; at rest the rigid body has
    # no restoring moment; tilting the hover thrust -m g (body z, z down) by roll or pitch
    # accelerates it sideways: dvx/dpitch = -g, dvy/droll = +g (north-east-down).
    mass, gravity, _ = vehicle_file(name)
    a = fc.linearize_plant(name).A
    expected = np.zeros((12, 12))
    expected[0:3, 3:6] = expected[6:9, 9:12] = np.eye(3)
    expected[9, 1], expected[10, 0] = -gravity, gravity
    np.testing.assert_allclose(a, expected, rtol=1e-9, atol=1e-9 * gravity)
    assert np.all(fc.linearize_plant(name).D == 0.0)


def test_input_matrix_at_a_tilted_rest_attitude_is_inverse_of_ip_t_and_rotation_over_mass():
    mass, _, inertia = vehicle_file("hummingbird-robot")
    q = np.array([0.2, -0.3, 0.5])
    b = fc.linearize_plant("hummingbird-robot", attitude=q).B
    np.testing.assert_allclose(b[RATE, TORQUE], np.linalg.inv(inertia_matrix(inertia, q)),
                               rtol=1e-8)
    np.testing.assert_allclose(b[VELOCITY, FORCE], rotation_inertial_from_body(q) / mass,
                               rtol=1e-8, atol=1e-8 / mass)


@pytest.mark.parametrize("name", ["unit", "hummingbird-robot"])
def test_hover_trim_commands_minus_mg_along_body_z_and_no_torque(name):
    mass, gravity, _ = vehicle_file(name)
    point = fc.trim_plant(name)
    np.testing.assert_allclose(point.inputs[:6], [0, 0, 0, 0, 0, -mass * gravity],
                               atol=1e-12 * mass * gravity)
    assert np.all(point.inputs[6:] == 0.0)
    assert np.abs(point.result.residual).max() <= 1e-12 * gravity


def test_trim_at_a_tilted_attitude_holds_the_body_with_a_force_of_size_mg():
    mass, gravity, _ = vehicle_file("unit")
    q = np.array([0.1, 0.2, -0.4])
    point = fc.trim_plant("unit", attitude=q)
    force = point.inputs[3:6]
    np.testing.assert_allclose(rotation_inertial_from_body(q) @ force, [0, 0, -mass * gravity],
                               atol=1e-12)
    np.testing.assert_array_equal(point.states[:3], q)


@pytest.mark.parametrize("name", ["unit", "hummingbird-robot"])
def test_python_control_find_operating_point_on_the_plant_system_agrees_with_trim_plant(name):
    import control
    sys = fc.plant_system(name)
    # the 12 states held at rest, the disturbance inputs at zero, the commands free:
    # 24 conditions on 6 unknowns, so least squares ("lm")
    with pytest.warns(UserWarning, match="number of constraints"):
        found = control.find_operating_point(sys, np.zeros(12), np.zeros(12), ix=range(12),
                                             iu=range(6, 12), root_method="lm")
    mass, gravity, _ = vehicle_file(name)
    np.testing.assert_allclose(found.inputs, fc.trim_plant(name).inputs,
                               atol=1e-9 * mass * gravity)
