"""Vehicle files: shipped values, validation and clear errors."""
import numpy as np
import pytest

from fwmav.errors import ConfigError
from fwmav.vehicle.attitude import attitude_acceleration
from fwmav.vehicle.model import load_vehicle, shipped_vehicles
from fwmav.vehicle.position import position_acceleration


def test_shipped_vehicles_include_default_and_unit():
    assert {"hummingbird-robot", "unit"} <= set(shipped_vehicles())


def test_hummingbird_robot_has_published_mass_and_full_inertia_tensor():
    v = load_vehicle("hummingbird-robot")
    assert v.mass == pytest.approx(12.4481e-3)
    assert v.inertia[0, 1] == pytest.approx(-76.8896e-9)
    assert v.inertia[2, 2] == pytest.approx(2440.9505e-9)
    np.testing.assert_array_equal(v.inertia, v.inertia.T)
    assert v.wing["wingbeat_frequency"] == 34.0


def write(tmp_path, body):
    path = tmp_path / "v.toml"
    path.write_text(body)
    return path


def test_user_vehicle_file_loads_by_path(tmp_path):
    v = load_vehicle(write(tmp_path, "[vehicle]\nmass = 2.0\ninertia = [1.0, 2.0, 3.0]\n"))
    np.testing.assert_array_equal(v.inertia, np.diag([1.0, 2.0, 3.0]))


@pytest.mark.parametrize("body, message", [
    ("[vehicle]\nmass = 1.0\ninertia = [[1,0,0],[0,-1,0],[0,0,1]]\n", "positive definite"),
    ("[vehicle]\nmass = 1.0\ninertia = [[1,0.5,0],[0,1,0],[0,0,1]]\n", "symmetric"),
    ("[vehicle]\nmass = -1.0\ninertia = 1.0\n", "mass must be positive"),
    ("[vehicle]\ninertia = 1.0\n", "missing field 'mass'"),
    ("[vehicle\nmass = 1.0\n", "malformed TOML"),
])
def test_invalid_vehicle_files_raise_config_error_naming_the_problem(tmp_path, body, message):
    with pytest.raises(ConfigError, match=message):
        load_vehicle(write(tmp_path, body))


def test_unknown_vehicle_name_lists_the_shipped_ones():
    with pytest.raises(ConfigError, match="hummingbird-robot"):
        load_vehicle("no-such-vehicle")


def test_hover_force_balances_gravity_with_z_axis_down():
    v = load_vehicle("unit")
    level = np.zeros(3)
    # Eq. (61): M_t q̈ = R_IB u + D − G_t with G_t = [0, 0, −m g]: an upward (−z) thrust m g hovers.
    acc = position_acceleration(v.mass, v.gravity, level, np.array([0, 0, -v.mass * v.gravity]),
                                np.zeros(3))
    np.testing.assert_allclose(acc, 0.0, atol=1e-15)


def test_attitude_acceleration_inverts_eq3():
    v = load_vehicle("hummingbird-robot")
    q, dq = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.1, -0.4])
    u, d = np.array([1e-5, -2e-5, 3e-6]), np.array([1e-6, 0, 0])
    ddq = attitude_acceleration(v.inertia, q, dq, u, d)
    from fwmav.vehicle.attitude import coriolis_matrix, inertia_matrix
    np.testing.assert_allclose(inertia_matrix(v.inertia, q) @ ddq
                               + coriolis_matrix(v.inertia, q, dq) @ dq, u + d, rtol=1e-10)
